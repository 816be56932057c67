# Everyday materials for `probeplan lab sample`: what generated objects are made of, by property class.
#
# Every number is a range [low, high] (a single number is a fixed value) in SI units:
#   young_modulus Pa; yield_strain dimensionless (0 = no yield before failure: elastic to the end);
#   density kg/m^3 (of the object as a whole, foams and fabrics with their air); damping s (Rayleigh
#   time: damping = damping x stiffness); poisson dimensionless.
# Sizes are metres, per shape the material comes in (everyday objects of that material):
#   rod: length, diameter; sheet: length, width, thickness; disc: diameter, thickness;
#   box: x, y, z; cylinder / cone: radius, height; sphere: radius.
# `source` names the reference of the material values (keys of `sources`); `note` says how a value
# was derived when it is not read straight off the reference. Yield strain is yield stress / modulus.
# Damping is not a handbook value: it is the relaxation time of the spring-damper standing for the
# material's internal friction, chosen from how fast the object visibly settles (foams fastest to
# slowest recovery; see docs/lab.md, "supported range").
#
# The property class is what the object does under the probing robot (paper definitions): rigid keeps
# its shape under the robot's forces; bendable (1D), foldable (2D), compressible (3D) deform and come
# back; plastic deforms and keeps the new shape. Whether an object of a material and size really does
# that under this robot (25 N per arm axis, 1 N m per wrist, a 22 N push) is checked by the generator
# from the numbers (probeplan.lab.sample), which redraws sizes that would not.

sources:
  callister: "W. D. Callister, D. G. Rethwisch, Materials Science and Engineering: An Introduction, 10th ed., Wiley, 2018 (Table 6.1 moduli; Appendix B properties of selected materials)"
  ashby: "M. F. Ashby, Materials Selection in Mechanical Design, 5th ed., Butterworth-Heinemann, 2017 (Appendix A, data for engineering materials)"
  wood: "Forest Products Laboratory, Wood Handbook: Wood as an Engineering Material, General Technical Report FPL-GTR-282, USDA, 2021 (ch. 5, mechanical properties of clear wood)"
  asm: "ASM Handbook Vol. 2, Properties and Selection: Nonferrous Alloys and Special-Purpose Materials, ASM International, 1990 (1100-O / 8011-O aluminium, C11000 annealed copper, pure lead)"
  foam: "L. J. Gibson, M. F. Ashby, Cellular Solids: Structure and Properties, 2nd ed., Cambridge University Press, 1997 (ch. 5, elastomeric and flexible polyurethane foams)"
  rubber: "A. N. Gent (ed.), Engineering with Rubber, 3rd ed., Hanser, 2012 (ch. 1 and 4; Young's modulus from Shore A hardness)"
  paper: "K. Niskanen (ed.), Mechanics of Paper Products, De Gruyter, 2012 (ch. 2 and 5, in-plane stiffness and yield of paper)"
  textile: "B. P. Saville, Physical Testing of Textiles, Woodhead, 1999 (ch. 8, bending rigidity of fabrics, Kawabata KES-FB2)"
  polymer: "J. E. Mark (ed.), Physical Properties of Polymers Handbook, 2nd ed., Springer, 2007 (moduli and yield of ABS, PP, PMMA, nylon 6/6, PU elastomers, PVC)"
  clay: "J. F. Steffe, Rheological Methods in Food Process Engineering, 2nd ed., Freeman Press, 1996 (dough), and the plasticine data in Ashby (elastomer-like soft solids); order-of-magnitude values"

# Everyday sizes shared by the materials below (a material may override any of them).
sizes:
  rod: {length: [0.08, 0.30]}
  sheet: {length: [0.10, 0.30], width: [0.08, 0.24]}
  disc: {diameter: [0.08, 0.24]}
  box: {x: [0.04, 0.12], y: [0.035, 0.10], z: [0.03, 0.09]}
  cylinder: {radius: [0.02, 0.05], height: [0.04, 0.10]}
  cone: {radius: [0.025, 0.05], height: [0.045, 0.09]}
  sphere: {radius: [0.02, 0.045]}

materials:
  # ---------------------------------------------------------------- rigid
  pine:
    class: rigid
    description: pine wood
    young_modulus: [8.5e9, 12.0e9]     # along the grain, Wood Handbook Table 5-3a (eastern white to loblolly pine)
    yield_strain: [0.004, 0.006]       # compression parallel to grain 33-49 MPa / modulus
    density: [370, 560]
    damping: 0.002
    poisson: 0.35
    source: wood
    shapes:
      rod: {length: [0.10, 0.30], diameter: [0.012, 0.025]}     # dowels
      sheet: {thickness: [0.008, 0.018]}                         # boards
      box: {}
      cylinder: {}
      cone: {}
    colours: [[0.80, 0.64, 0.42, 1], [0.72, 0.55, 0.33, 1], [0.88, 0.74, 0.52, 1]]
  oak:
    class: rigid
    description: oak wood
    young_modulus: [11.0e9, 13.7e9]    # Wood Handbook Table 5-3a, red and white oak
    yield_strain: [0.003, 0.004]       # compression parallel to grain 45-52 MPa / modulus
    density: [630, 750]
    damping: 0.002
    poisson: 0.35
    source: wood
    shapes:
      rod: {length: [0.10, 0.30], diameter: [0.012, 0.025]}
      box: {}
      sphere: {}
      disc: {thickness: [0.010, 0.020]}                          # coasters, trivets
    colours: [[0.50, 0.32, 0.16, 1], [0.60, 0.40, 0.22, 1]]
  abs:
    class: rigid
    description: ABS plastic
    young_modulus: [2.0e9, 2.6e9]
    yield_strain: [0.015, 0.02]        # yield 40-50 MPa / modulus
    density: [1040, 1060]
    damping: 0.003
    poisson: 0.35
    source: polymer
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
      sheet: {thickness: [0.008, 0.015]}
    colours: [[0.90, 0.10, 0.10, 1], [0.10, 0.25, 0.80, 1], [0.95, 0.95, 0.93, 1], [0.15, 0.15, 0.15, 1], [0.95, 0.80, 0.10, 1]]
  acrylic:
    class: rigid
    description: acrylic (PMMA)
    young_modulus: [2.9e9, 3.3e9]
    yield_strain: [0.02, 0.025]        # 65-75 MPa / modulus (brittle near this strain)
    density: [1170, 1200]
    damping: 0.002
    poisson: 0.37
    source: polymer
    shapes:
      rod: {length: [0.10, 0.30], diameter: [0.015, 0.025]}
      disc: {thickness: [0.008, 0.015]}
      cylinder: {}
      box: {}
    colours: [[0.85, 0.90, 0.95, 0.55], [0.95, 0.55, 0.10, 0.8], [0.20, 0.70, 0.30, 0.8]]
  steel:
    class: rigid
    description: steel
    young_modulus: [1.95e11, 2.10e11]  # carbon and stainless steel, Callister Table 6.1
    yield_strain: [0.0012, 0.0025]     # yield 250-500 MPa / modulus
    density: [7800, 8000]
    damping: 0.001
    poisson: 0.29
    source: callister
    shapes:
      rod: {length: [0.10, 0.30], diameter: [0.008, 0.016]}
      cylinder: {radius: [0.015, 0.035], height: [0.03, 0.08]}
      sphere: {radius: [0.015, 0.03]}
      box: {x: [0.03, 0.08], y: [0.025, 0.06], z: [0.02, 0.05]}
    colours: [[0.62, 0.63, 0.66, 1], [0.45, 0.46, 0.50, 1]]
  aluminium_alloy:
    class: rigid
    description: aluminium alloy 6061-T6
    young_modulus: 6.9e10
    yield_strain: 0.004                # yield 276 MPa / modulus (ASM Vol. 2)
    density: 2700
    damping: 0.001
    poisson: 0.33
    source: asm
    shapes:
      rod: {length: [0.10, 0.30], diameter: [0.010, 0.020]}
      box: {}
      cylinder: {}
      sheet: {thickness: [0.006, 0.012]}
    colours: [[0.78, 0.79, 0.82, 1], [0.70, 0.20, 0.20, 1], [0.20, 0.30, 0.70, 1]]
  glass:
    class: rigid
    description: soda-lime glass
    young_modulus: [6.9e10, 7.4e10]
    yield_strain: 0                    # brittle: elastic until it breaks
    density: 2500
    damping: 0.001
    poisson: 0.23
    source: callister
    shapes:
      cylinder: {}
      sphere: {}
      disc: {thickness: [0.006, 0.012]}
    colours: [[0.80, 0.92, 0.88, 0.5], [0.35, 0.60, 0.40, 0.7]]

  # ---------------------------------------------------------------- bendable (elastic rods)
  natural_rubber:
    class: bendable
    description: natural rubber cord
    young_modulus: [1.0e6, 4.0e6]      # Shore 35-70 A
    yield_strain: 0
    density: [920, 1100]
    damping: [0.02, 0.05]
    poisson: 0.45                      # nearly incompressible (0.49); the lab takes at most 0.45
    source: rubber
    shapes:
      rod: {diameter: [0.003, 0.012]}
    colours: [[0.15, 0.15, 0.15, 1], [0.85, 0.25, 0.15, 1], [0.90, 0.80, 0.55, 1]]
  silicone_rubber:
    class: bendable
    description: silicone rubber tube or cord
    young_modulus: [1.0e6, 5.0e6]      # Shore 30-70 A
    yield_strain: 0
    density: [1100, 1250]
    damping: [0.02, 0.05]
    poisson: 0.45
    source: rubber
    shapes:
      rod: {diameter: [0.004, 0.016]}
    colours: [[0.95, 0.45, 0.10, 1], [0.90, 0.30, 0.50, 1], [0.92, 0.92, 0.88, 1], [0.20, 0.35, 0.85, 1]]
  polyurethane_elastomer:
    class: bendable
    description: polyurethane cord (soft elastomer)
    young_modulus: [4.0e6, 2.5e7]      # Shore 60-90 A
    yield_strain: 0
    density: [1100, 1250]
    damping: [0.01, 0.04]
    poisson: 0.45
    source: polymer
    shapes:
      rod: {diameter: [0.002, 0.008]}
    colours: [[0.95, 0.85, 0.15, 1], [0.10, 0.60, 0.30, 1], [0.85, 0.15, 0.15, 1]]
  soft_pvc:
    class: bendable
    description: plasticised PVC tubing (garden hose)
    young_modulus: [5.0e6, 2.0e7]      # flexible PVC, about 60-80 Shore A; a tube taken as a solid rod of the same bending stiffness
    yield_strain: 0
    density: [600, 900]                # a tube with its bore: 1200-1400 kg/m^3 of PVC, about half the volume
    damping: [0.02, 0.05]
    poisson: 0.4
    source: polymer
    note: "a hose of outer diameter D and bore d bends like a solid rod of the same D with E (1 - (d/D)^4); the range is that effective modulus"
    shapes:
      rod: {diameter: [0.008, 0.022]}
    colours: [[0.20, 0.60, 0.20, 1], [0.10, 0.30, 0.75, 1], [0.95, 0.60, 0.10, 1]]
  # ---------------------------------------------------------------- foldable (elastic sheets)
  cotton_cloth:
    class: foldable
    description: woven cotton cloth (napkin, towel, handkerchief)
    young_modulus: [2.0e5, 2.0e6]      # effective bending modulus E = 12 B / t^3 from KES bending rigidity B
    yield_strain: 0
    density: [300, 600]                # fabric with its air: areal mass 150-400 g/m^2 over its thickness
    damping: [0.03, 0.06]
    poisson: 0.3
    source: textile
    note: "cloth has no continuum modulus; the effective modulus reproduces the measured bending rigidity at the given thickness"
    shapes:
      sheet: {length: [0.12, 0.32], width: [0.10, 0.30], thickness: [0.0004, 0.0015]}
      disc: {thickness: [0.0005, 0.0015]}
    colours: [[0.95, 0.95, 0.92, 1], [0.20, 0.62, 0.30, 1], [0.20, 0.35, 0.80, 1], [0.90, 0.25, 0.20, 1], [0.95, 0.80, 0.25, 1]]
  felt:
    class: foldable
    description: wool or polyester felt
    young_modulus: [1.0e5, 1.0e6]      # effective bending modulus, as for cloth
    yield_strain: 0
    density: [150, 350]
    damping: [0.03, 0.06]
    poisson: 0.3
    source: textile
    shapes:
      sheet: {thickness: [0.0015, 0.004]}
      disc: {thickness: [0.0015, 0.004]}
    colours: [[0.85, 0.15, 0.20, 1], [0.25, 0.25, 0.28, 1], [0.30, 0.55, 0.25, 1], [0.95, 0.75, 0.20, 1]]
  neoprene:
    class: foldable
    description: neoprene (polychloroprene) sheet
    young_modulus: [1.0e6, 6.0e6]      # Shore 40-70 A solid sheet; foamed sheet lower
    yield_strain: 0
    density: [300, 1300]               # foamed (wetsuit) to solid sheet
    damping: [0.02, 0.05]
    poisson: 0.4
    source: rubber
    shapes:
      sheet: {thickness: [0.001, 0.004]}
      disc: {thickness: [0.001, 0.004]}
    colours: [[0.12, 0.12, 0.14, 1], [0.15, 0.30, 0.70, 1], [0.80, 0.20, 0.20, 1]]
  silicone_sheet:
    class: foldable
    description: silicone rubber mat
    young_modulus: [1.0e6, 5.0e6]
    yield_strain: 0
    density: [1100, 1250]
    damping: [0.02, 0.05]
    poisson: 0.45
    source: rubber
    shapes:
      sheet: {thickness: [0.0008, 0.003]}
      disc: {thickness: [0.0008, 0.003]}
    colours: [[0.80, 0.12, 0.12, 1], [0.20, 0.35, 0.85, 1], [0.95, 0.55, 0.70, 1], [0.40, 0.70, 0.35, 1]]
  latex_sheet:
    class: foldable
    description: latex (natural rubber) sheet
    young_modulus: [1.0e6, 2.5e6]
    yield_strain: 0
    density: [920, 1000]
    damping: [0.02, 0.04]
    poisson: 0.45
    source: rubber
    shapes:
      sheet: {thickness: [0.0003, 0.0015]}
    colours: [[0.95, 0.85, 0.60, 1], [0.85, 0.20, 0.25, 1], [0.20, 0.40, 0.85, 1]]

  # ---------------------------------------------------------------- compressible (foams and sponges)
  pu_foam:
    class: compressible
    description: flexible polyurethane foam
    young_modulus: [3.0e3, 2.0e4]      # low-density flexible PU foam, Gibson & Ashby ch. 5 (E* = C E_s (rho*/rho_s)^2)
    yield_strain: 0
    density: [18, 40]
    damping: [0.02, 0.06]
    poisson: [0.2, 0.3]
    source: foam
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
    colours: [[0.92, 0.92, 0.86, 1], [0.96, 0.84, 0.12, 1], [0.35, 0.45, 0.90, 1], [0.95, 0.55, 0.65, 1]]
  kitchen_sponge:
    class: compressible
    description: kitchen sponge (wet cellulose or PU sponge)
    young_modulus: [4.0e3, 2.0e4]
    yield_strain: 0
    density: [30, 70]
    damping: [0.03, 0.06]
    poisson: [0.2, 0.3]
    source: foam
    shapes:
      box: {x: [0.07, 0.12], y: [0.05, 0.08], z: [0.02, 0.05]}
      cylinder: {}
    colours: [[0.96, 0.84, 0.12, 1], [0.20, 0.65, 0.30, 1], [0.95, 0.45, 0.30, 1], [0.30, 0.45, 0.90, 1]]
  memory_foam:
    class: compressible
    description: viscoelastic (memory) foam, slow to recover
    young_modulus: [1.0e3, 8.0e3]
    yield_strain: 0
    density: [40, 90]
    damping: [0.08, 0.15]              # slow recovery; the probe watches 1.2 s after it lets go
    poisson: 0.2
    source: foam
    shapes:
      box: {}
      cylinder: {}
    colours: [[0.95, 0.95, 0.90, 1], [0.60, 0.65, 0.95, 1], [0.70, 0.60, 0.85, 1]]
  latex_foam:
    class: compressible
    description: latex foam rubber
    young_modulus: [8.0e3, 3.0e4]
    yield_strain: 0
    density: [60, 100]
    damping: [0.02, 0.05]
    poisson: 0.25
    source: foam
    shapes:
      box: {}
      sphere: {}
      cylinder: {}
    colours: [[0.95, 0.88, 0.70, 1], [0.85, 0.30, 0.25, 1]]

  # ---------------------------------------------------------------- plastic (keep the deformation)
  aluminium_foil:
    class: plastic
    description: heavy aluminium foil (8011-O, tray and lid stock)
    young_modulus: [6.8e10, 7.0e10]
    yield_strain: [0.0004, 0.0006]     # yield about 30-40 MPa, O temper
    density: 2700
    damping: 0.01
    poisson: 0.33
    source: asm
    shapes:
      sheet: {thickness: [0.00005, 0.0001]}   # household foil (11-25 um) keeps only a faint crease from this robot's unpressed fold (docs/lab.md)
    colours: [[0.80, 0.81, 0.84, 1], [0.72, 0.73, 0.76, 1]]
  aluminium_sheet:
    class: plastic
    description: soft aluminium sheet or wire (1100-O)
    young_modulus: 6.9e10
    yield_strain: [0.0005, 0.0007]     # yield 34-48 MPa
    density: 2700
    damping: 0.01
    poisson: 0.33
    source: asm
    shapes:
      sheet: {thickness: [0.0001, 0.0003]}
      disc: {thickness: [0.0001, 0.0003]}
      rod: {diameter: [0.002, 0.004]}
    colours: [[0.78, 0.79, 0.82, 1], [0.50, 0.20, 0.70, 1], [0.15, 0.55, 0.25, 1], [0.85, 0.65, 0.15, 1]]
  copper:
    class: plastic
    description: annealed copper wire or foil (C11000)
    young_modulus: [1.15e11, 1.25e11]
    yield_strain: [0.0005, 0.0006]     # yield about 69 MPa, annealed
    density: 8960
    damping: 0.01
    poisson: 0.34
    source: asm
    shapes:
      rod: {diameter: [0.002, 0.003]}
      sheet: {thickness: [0.00005, 0.0002]}
    colours: [[0.85, 0.50, 0.30, 1], [0.75, 0.42, 0.25, 1]]
  lead:
    class: plastic
    description: lead wire or sheet
    young_modulus: [1.4e10, 1.6e10]
    yield_strain: [0.0003, 0.0006]     # yield about 5-9 MPa
    density: 11340
    damping: 0.01
    poisson: 0.44
    source: asm
    shapes:
      rod: {diameter: [0.002, 0.005]}
      sheet: {thickness: [0.0003, 0.0008]}
    colours: [[0.42, 0.43, 0.46, 1], [0.55, 0.56, 0.58, 1]]
  paper:
    class: plastic
    description: paper and card (heavy craft paper to thin card)
    young_modulus: [2.0e9, 6.0e9]      # in-plane modulus, machine and cross direction
    yield_strain: [0.002, 0.004]       # the end of the linear part of the stress-strain curve
    density: [650, 850]
    damping: 0.01
    poisson: 0.3
    source: paper
    shapes:
      sheet: {thickness: [0.0002, 0.0004]}   # office paper (70-120 um) creases only where a fold is pressed
      disc: {thickness: [0.0002, 0.0004]}
    colours: [[0.95, 0.95, 0.93, 1], [0.95, 0.50, 0.12, 1], [0.20, 0.45, 0.85, 1], [0.60, 0.45, 0.30, 1], [0.95, 0.85, 0.20, 1]]
  modelling_clay:
    class: plastic
    description: modelling clay (plasticine)
    young_modulus: [1.0e5, 1.0e6]
    yield_strain: [0.005, 0.02]        # flows past a few kPa
    density: [1500, 1900]
    damping: 0.002
    poisson: 0.4
    source: clay
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
      rod: {length: [0.08, 0.20], diameter: [0.008, 0.015]}
    colours: [[0.78, 0.13, 0.10, 1], [0.15, 0.35, 0.80, 1], [0.20, 0.60, 0.25, 1], [0.95, 0.80, 0.15, 1]]
  play_dough:
    class: plastic
    description: play dough (salt dough)
    young_modulus: [2.0e4, 1.5e5]
    yield_strain: [0.01, 0.04]
    density: [1200, 1500]
    damping: 0.003
    poisson: 0.4
    source: clay
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
    colours: [[0.95, 0.95, 0.90, 1], [0.90, 0.30, 0.55, 1], [0.30, 0.70, 0.35, 1], [0.95, 0.60, 0.15, 1]]
  putty:
    class: plastic
    description: glazing or poster putty
    young_modulus: [1.0e5, 5.0e5]
    yield_strain: [0.005, 0.015]
    density: [1500, 2000]
    damping: 0.004
    poisson: 0.4
    source: clay
    shapes:
      cylinder: {}
      box: {}
      sphere: {}
    colours: [[0.94, 0.94, 0.92, 1], [0.80, 0.72, 0.55, 1], [0.55, 0.55, 0.60, 1]]
