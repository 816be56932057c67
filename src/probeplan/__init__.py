"""probeplan: learn the physical properties of unseen objects by acting on them, then plan with them.

The package tree follows the pipeline:

- ``reasoner``   — perception (detect, annotate, name) and property probing, with the knowledge base
- ``knowledge``  — the knowledge base K of objects whose properties are known
- ``domain``     — the domain generator: predicates and actions from properties and constraints
- ``instance``   — the instance descriptor: initial and goal states from objects and instruction
- ``planning``   — task planners (classical and language-model) and the replanning loop
- ``validation`` — the plan validator and the sandbox that runs plan scripts
- ``lab``        — where the robot acts: the MuJoCo simulator, or a real robot behind the same interface
- ``llm``        — language-model backends, prompts and answer parsing
- ``bench``      — the paper's evaluation
"""

__version__ = "0.1.0"
