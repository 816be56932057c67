# The paper's published evaluation numbers (Park et al., Sec. 5, Table 1a–c, Fig. 8b, Fig. 9a),
# kept as data so every report can place our measurements beside them. Percentages.
# Model behind them: GPT-4o, temperature 0.2, top_p 0.7 (text) / 0.1 (images), T = 10 trials.
source: "Park et al., Understanding Physical Properties of Unseen Deformable Objects by Leveraging LLMs and Robot Actions"
model: gpt-4o
trials: 10

# Table 1b: object detection over 38 instances x 10 trials, per input variant.
# Missing and hallucination figures are shares of the 380 trials.
detection:
  None:     {success: 97.63, missing: 1.84, hallucinations: 0.53}
  BB:       {success: 99.37, missing: 0.00, hallucinations: 0.53}
  Graph:    {success: 100.00, missing: 0.00, hallucinations: 0.00}
  BB+Graph: {success: 100.00, missing: 0.00, hallucinations: 0.00}

# Table 1a: object naming with BB+Graph detection; per object index, over every occurrence
# in the 38 instances x 10 trials (1840 names).
naming:
  names: 1840
  objects:
    "1":  {dim: 100.00, shape: 100.00, total: 100.00}
    "2":  {dim: 100.00, shape: 100.00, total: 100.00}
    "3":  {dim: 100.00, shape: 100.00, total: 100.00}
    "4":  {dim: 100.00, shape: 100.00, total: 100.00}
    "5":  {dim: 100.00, shape: 71.88, total: 71.88}
    "6":  {dim: 95.38, shape: 100.00, total: 95.38}
    "7":  {dim: 100.00, shape: 100.00, total: 100.00}
    "8":  {dim: 100.00, shape: 100.00, total: 100.00}
    "9":  {dim: 96.36, shape: 100.00, total: 96.36}
    "10": {dim: 100.00, shape: 100.00, total: 100.00}
    "11": {dim: 100.00, shape: 100.00, total: 100.00}
    "12": {dim: 100.00, shape: 100.00, total: 100.00}
    "13": {dim: 100.00, shape: 97.06, total: 97.06}
    "14": {dim: 100.00, shape: 100.00, total: 100.00}

# Table 1c: property probing accuracy per object (10 trials each) and per method.
# The paper has no offline method; `measured` is ours alone.
probing:
  methods: [image, image+name, robot, robot+tree]
  objects:
    "1":  {image: 0.00,   image+name: 0.00,   robot: 100.00, robot+tree: 100.00}
    "2":  {image: 0.00,   image+name: 0.00,   robot: 0.00,   robot+tree: 0.00}
    "3":  {image: 80.00,  image+name: 20.00,  robot: 100.00, robot+tree: 100.00}
    "4":  {image: 100.00, image+name: 100.00, robot: 100.00, robot+tree: 100.00}
    "5":  {image: 100.00, image+name: 0.00,   robot: 100.00, robot+tree: 100.00}
    "6":  {image: 0.00,   image+name: 0.00,   robot: 0.00,   robot+tree: 40.00}
    "7":  {image: 90.00,  image+name: 0.00,   robot: 100.00, robot+tree: 100.00}
    "8":  {image: 0.00,   image+name: 0.00,   robot: 100.00, robot+tree: 100.00}
    "9":  {image: 60.00,  image+name: 100.00, robot: 0.00,   robot+tree: 0.00}
    "10": {image: 0.00,   image+name: 0.00,   robot: 100.00, robot+tree: 100.00}
    "11": {image: 0.00,   image+name: 0.00,   robot: 100.00, robot+tree: 40.00}
    "12": {image: 30.00,  image+name: 0.00,   robot: 100.00, robot+tree: 90.00}
    "13": {image: 0.00,   image+name: 0.00,   robot: 100.00, robot+tree: 60.00}
    "14": {image: 20.00,  image+name: 100.00, robot: 100.00, robot+tree: 100.00}
  overall: {image: 34.29, image+name: 22.86, robot: 78.57, robot+tree: 73.57}

# Fig. 8b: look-alike objects 5, A, B (white_3D_cylinder) and 7, C (yellow_2D_rectangle),
# 10 trials each with robot and robot+tree. The paper gives these aggregates only.
lookalikes:
  objects: ["5", "A", "B", "7", "C"]
  overall: 82.00                      # both methods, all five objects
  three_d: {robot: 96.67, robot+tree: 100.00}   # objects 5, A, B

# Fig. 9a: task planning over 38 instances x 10 trials (380), success after 0..5 replans.
planning:
  replans: [0, 1, 2, 3, 4, 5]
  case_i: [77.89, 92.63, 97.11, 98.16, 98.68, 98.95]   # constraints not violated
  overall: [76.05, 90.53, 95.00, 96.05, 96.58, 96.84]  # constraints kept and goal reached
  case_ii_initial: 8                                   # trials: constraints kept, goal missed
