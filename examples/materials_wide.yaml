# The bundled materials table (src/probeplan/lab/materials.yaml) with every length, width, diameter, side,
# radius and height widened to the whole range the lab supports (docs/lab.md, "Supported range"); thicknesses
# and rod diameters stay the materials' own. A harder test set than the everyday sizes, with stubby rods, narrow
# strips, flat discs, long bars and 1 cm balls among them:
#   probeplan lab sample --n 300 --seed 31 --table examples/materials_wide.yaml -o DIR
sources:
  callister: 'W. D. Callister, D. G. Rethwisch, Materials Science and Engineering:
    An Introduction, 10th ed., Wiley, 2018 (Table 6.1 moduli; Appendix B properties
    of selected materials)'
  ashby: M. F. Ashby, Materials Selection in Mechanical Design, 5th ed., Butterworth-Heinemann,
    2017 (Appendix A, data for engineering materials)
  wood: 'Forest Products Laboratory, Wood Handbook: Wood as an Engineering Material,
    General Technical Report FPL-GTR-282, USDA, 2021 (ch. 5, mechanical properties
    of clear wood)'
  asm: 'ASM Handbook Vol. 2, Properties and Selection: Nonferrous Alloys and Special-Purpose
    Materials, ASM International, 1990 (1100-O / 8011-O aluminium, C11000 annealed
    copper, pure lead)'
  foam: 'L. J. Gibson, M. F. Ashby, Cellular Solids: Structure and Properties, 2nd
    ed., Cambridge University Press, 1997 (ch. 5, elastomeric and flexible polyurethane
    foams)'
  rubber: A. N. Gent (ed.), Engineering with Rubber, 3rd ed., Hanser, 2012 (ch. 1
    and 4; Young's modulus from Shore A hardness)
  paper: K. Niskanen (ed.), Mechanics of Paper Products, De Gruyter, 2012 (ch. 2 and
    5, in-plane stiffness and yield of paper)
  textile: B. P. Saville, Physical Testing of Textiles, Woodhead, 1999 (ch. 8, bending
    rigidity of fabrics, Kawabata KES-FB2)
  polymer: J. E. Mark (ed.), Physical Properties of Polymers Handbook, 2nd ed., Springer,
    2007 (moduli and yield of ABS, PP, PMMA, nylon 6/6, PU elastomers, PVC)
  clay: J. F. Steffe, Rheological Methods in Food Process Engineering, 2nd ed., Freeman
    Press, 1996 (dough), and the plasticine data in Ashby (elastomer-like soft solids);
    order-of-magnitude values
sizes:
  rod:
    length:
    - 0.03
    - 0.4
  sheet:
    length:
    - 0.03
    - 0.4
    width:
    - 0.02
    - 0.4
  disc:
    diameter:
    - 0.03
    - 0.4
  box:
    x:
    - 0.01
    - 0.2
    y:
    - 0.01
    - 0.2
    z:
    - 0.01
    - 0.2
  cylinder:
    radius:
    - 0.005
    - 0.1
    height:
    - 0.01
    - 0.2
  cone:
    radius:
    - 0.005
    - 0.1
    height:
    - 0.01
    - 0.2
  sphere:
    radius:
    - 0.005
    - 0.1
materials:
  pine:
    class: rigid
    description: pine wood
    young_modulus:
    - 8.5e9
    - 12.0e9
    yield_strain:
    - 0.004
    - 0.006
    density:
    - 370
    - 560
    damping: 0.002
    poisson: 0.35
    source: wood
    shapes:
      rod:
        diameter:
        - 0.012
        - 0.025
      sheet:
        thickness:
        - 0.008
        - 0.018
      box: {}
      cylinder: {}
      cone: {}
    colours:
    - - 0.8
      - 0.64
      - 0.42
      - 1
    - - 0.72
      - 0.55
      - 0.33
      - 1
    - - 0.88
      - 0.74
      - 0.52
      - 1
  oak:
    class: rigid
    description: oak wood
    young_modulus:
    - 11.0e9
    - 13.7e9
    yield_strain:
    - 0.003
    - 0.004
    density:
    - 630
    - 750
    damping: 0.002
    poisson: 0.35
    source: wood
    shapes:
      rod:
        diameter:
        - 0.012
        - 0.025
      box: {}
      sphere: {}
      disc:
        thickness:
        - 0.01
        - 0.02
    colours:
    - - 0.5
      - 0.32
      - 0.16
      - 1
    - - 0.6
      - 0.4
      - 0.22
      - 1
  abs:
    class: rigid
    description: ABS plastic
    young_modulus:
    - 2.0e9
    - 2.6e9
    yield_strain:
    - 0.015
    - 0.02
    density:
    - 1040
    - 1060
    damping: 0.003
    poisson: 0.35
    source: polymer
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
      sheet:
        thickness:
        - 0.008
        - 0.015
    colours:
    - - 0.9
      - 0.1
      - 0.1
      - 1
    - - 0.1
      - 0.25
      - 0.8
      - 1
    - - 0.95
      - 0.95
      - 0.93
      - 1
    - - 0.15
      - 0.15
      - 0.15
      - 1
    - - 0.95
      - 0.8
      - 0.1
      - 1
  acrylic:
    class: rigid
    description: acrylic (PMMA)
    young_modulus:
    - 2.9e9
    - 3.3e9
    yield_strain:
    - 0.02
    - 0.025
    density:
    - 1170
    - 1200
    damping: 0.002
    poisson: 0.37
    source: polymer
    shapes:
      rod:
        diameter:
        - 0.015
        - 0.025
      disc:
        thickness:
        - 0.008
        - 0.015
      cylinder: {}
      box: {}
    colours:
    - - 0.85
      - 0.9
      - 0.95
      - 0.55
    - - 0.95
      - 0.55
      - 0.1
      - 0.8
    - - 0.2
      - 0.7
      - 0.3
      - 0.8
  steel:
    class: rigid
    description: steel
    young_modulus:
    - 1.95e11
    - 2.10e11
    yield_strain:
    - 0.0012
    - 0.0025
    density:
    - 7800
    - 8000
    damping: 0.001
    poisson: 0.29
    source: callister
    shapes:
      rod:
        diameter:
        - 0.008
        - 0.016
      cylinder: {}
      sphere: {}
      box: {}
    colours:
    - - 0.62
      - 0.63
      - 0.66
      - 1
    - - 0.45
      - 0.46
      - 0.5
      - 1
  aluminium_alloy:
    class: rigid
    description: aluminium alloy 6061-T6
    young_modulus: 6.9e10
    yield_strain: 0.004
    density: 2700
    damping: 0.001
    poisson: 0.33
    source: asm
    shapes:
      rod:
        diameter:
        - 0.01
        - 0.02
      box: {}
      cylinder: {}
      sheet:
        thickness:
        - 0.006
        - 0.012
    colours:
    - - 0.78
      - 0.79
      - 0.82
      - 1
    - - 0.7
      - 0.2
      - 0.2
      - 1
    - - 0.2
      - 0.3
      - 0.7
      - 1
  glass:
    class: rigid
    description: soda-lime glass
    young_modulus:
    - 6.9e10
    - 7.4e10
    yield_strain: 0
    density: 2500
    damping: 0.001
    poisson: 0.23
    source: callister
    shapes:
      cylinder: {}
      sphere: {}
      disc:
        thickness:
        - 0.006
        - 0.012
    colours:
    - - 0.8
      - 0.92
      - 0.88
      - 0.5
    - - 0.35
      - 0.6
      - 0.4
      - 0.7
  natural_rubber:
    class: bendable
    description: natural rubber cord
    young_modulus:
    - 1.0e6
    - 4.0e6
    yield_strain: 0
    density:
    - 920
    - 1100
    damping:
    - 0.02
    - 0.05
    poisson: 0.45
    source: rubber
    shapes:
      rod:
        diameter:
        - 0.003
        - 0.012
    colours:
    - - 0.15
      - 0.15
      - 0.15
      - 1
    - - 0.85
      - 0.25
      - 0.15
      - 1
    - - 0.9
      - 0.8
      - 0.55
      - 1
  silicone_rubber:
    class: bendable
    description: silicone rubber tube or cord
    young_modulus:
    - 1.0e6
    - 5.0e6
    yield_strain: 0
    density:
    - 1100
    - 1250
    damping:
    - 0.02
    - 0.05
    poisson: 0.45
    source: rubber
    shapes:
      rod:
        diameter:
        - 0.004
        - 0.016
    colours:
    - - 0.95
      - 0.45
      - 0.1
      - 1
    - - 0.9
      - 0.3
      - 0.5
      - 1
    - - 0.92
      - 0.92
      - 0.88
      - 1
    - - 0.2
      - 0.35
      - 0.85
      - 1
  polyurethane_elastomer:
    class: bendable
    description: polyurethane cord (soft elastomer)
    young_modulus:
    - 4.0e6
    - 2.5e7
    yield_strain: 0
    density:
    - 1100
    - 1250
    damping:
    - 0.01
    - 0.04
    poisson: 0.45
    source: polymer
    shapes:
      rod:
        diameter:
        - 0.002
        - 0.008
    colours:
    - - 0.95
      - 0.85
      - 0.15
      - 1
    - - 0.1
      - 0.6
      - 0.3
      - 1
    - - 0.85
      - 0.15
      - 0.15
      - 1
  soft_pvc:
    class: bendable
    description: plasticised PVC tubing (garden hose)
    young_modulus:
    - 5.0e6
    - 2.0e7
    yield_strain: 0
    density:
    - 600
    - 900
    damping:
    - 0.02
    - 0.05
    poisson: 0.4
    source: polymer
    note: a hose of outer diameter D and bore d bends like a solid rod of the same
      D with E (1 - (d/D)^4); the range is that effective modulus
    shapes:
      rod:
        diameter:
        - 0.008
        - 0.022
    colours:
    - - 0.2
      - 0.6
      - 0.2
      - 1
    - - 0.1
      - 0.3
      - 0.75
      - 1
    - - 0.95
      - 0.6
      - 0.1
      - 1
  cotton_cloth:
    class: foldable
    description: woven cotton cloth (napkin, towel, handkerchief)
    young_modulus:
    - 2.0e5
    - 2.0e6
    yield_strain: 0
    density:
    - 300
    - 600
    damping:
    - 0.03
    - 0.06
    poisson: 0.3
    source: textile
    note: cloth has no continuum modulus; the effective modulus reproduces the measured
      bending rigidity at the given thickness
    shapes:
      sheet:
        thickness:
        - 0.0004
        - 0.0015
      disc:
        thickness:
        - 0.0005
        - 0.0015
    colours:
    - - 0.95
      - 0.95
      - 0.92
      - 1
    - - 0.2
      - 0.62
      - 0.3
      - 1
    - - 0.2
      - 0.35
      - 0.8
      - 1
    - - 0.9
      - 0.25
      - 0.2
      - 1
    - - 0.95
      - 0.8
      - 0.25
      - 1
  felt:
    class: foldable
    description: wool or polyester felt
    young_modulus:
    - 1.0e5
    - 1.0e6
    yield_strain: 0
    density:
    - 150
    - 350
    damping:
    - 0.03
    - 0.06
    poisson: 0.3
    source: textile
    shapes:
      sheet:
        thickness:
        - 0.0015
        - 0.004
      disc:
        thickness:
        - 0.0015
        - 0.004
    colours:
    - - 0.85
      - 0.15
      - 0.2
      - 1
    - - 0.25
      - 0.25
      - 0.28
      - 1
    - - 0.3
      - 0.55
      - 0.25
      - 1
    - - 0.95
      - 0.75
      - 0.2
      - 1
  neoprene:
    class: foldable
    description: neoprene (polychloroprene) sheet
    young_modulus:
    - 1.0e6
    - 6.0e6
    yield_strain: 0
    density:
    - 300
    - 1300
    damping:
    - 0.02
    - 0.05
    poisson: 0.4
    source: rubber
    shapes:
      sheet:
        thickness:
        - 0.001
        - 0.004
      disc:
        thickness:
        - 0.001
        - 0.004
    colours:
    - - 0.12
      - 0.12
      - 0.14
      - 1
    - - 0.15
      - 0.3
      - 0.7
      - 1
    - - 0.8
      - 0.2
      - 0.2
      - 1
  silicone_sheet:
    class: foldable
    description: silicone rubber mat
    young_modulus:
    - 1.0e6
    - 5.0e6
    yield_strain: 0
    density:
    - 1100
    - 1250
    damping:
    - 0.02
    - 0.05
    poisson: 0.45
    source: rubber
    shapes:
      sheet:
        thickness:
        - 0.0008
        - 0.003
      disc:
        thickness:
        - 0.0008
        - 0.003
    colours:
    - - 0.8
      - 0.12
      - 0.12
      - 1
    - - 0.2
      - 0.35
      - 0.85
      - 1
    - - 0.95
      - 0.55
      - 0.7
      - 1
    - - 0.4
      - 0.7
      - 0.35
      - 1
  latex_sheet:
    class: foldable
    description: latex (natural rubber) sheet
    young_modulus:
    - 1.0e6
    - 2.5e6
    yield_strain: 0
    density:
    - 920
    - 1000
    damping:
    - 0.02
    - 0.04
    poisson: 0.45
    source: rubber
    shapes:
      sheet:
        thickness:
        - 0.0003
        - 0.0015
    colours:
    - - 0.95
      - 0.85
      - 0.6
      - 1
    - - 0.85
      - 0.2
      - 0.25
      - 1
    - - 0.2
      - 0.4
      - 0.85
      - 1
  pu_foam:
    class: compressible
    description: flexible polyurethane foam
    young_modulus:
    - 3.0e3
    - 2.0e4
    yield_strain: 0
    density:
    - 18
    - 40
    damping:
    - 0.02
    - 0.06
    poisson:
    - 0.2
    - 0.3
    source: foam
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
    colours:
    - - 0.92
      - 0.92
      - 0.86
      - 1
    - - 0.96
      - 0.84
      - 0.12
      - 1
    - - 0.35
      - 0.45
      - 0.9
      - 1
    - - 0.95
      - 0.55
      - 0.65
      - 1
  kitchen_sponge:
    class: compressible
    description: kitchen sponge (wet cellulose or PU sponge)
    young_modulus:
    - 4.0e3
    - 2.0e4
    yield_strain: 0
    density:
    - 30
    - 70
    damping:
    - 0.03
    - 0.06
    poisson:
    - 0.2
    - 0.3
    source: foam
    shapes:
      box: {}
      cylinder: {}
    colours:
    - - 0.96
      - 0.84
      - 0.12
      - 1
    - - 0.2
      - 0.65
      - 0.3
      - 1
    - - 0.95
      - 0.45
      - 0.3
      - 1
    - - 0.3
      - 0.45
      - 0.9
      - 1
  memory_foam:
    class: compressible
    description: viscoelastic (memory) foam, slow to recover
    young_modulus:
    - 1.0e3
    - 8.0e3
    yield_strain: 0
    density:
    - 40
    - 90
    damping:
    - 0.08
    - 0.15
    poisson: 0.2
    source: foam
    shapes:
      box: {}
      cylinder: {}
    colours:
    - - 0.95
      - 0.95
      - 0.9
      - 1
    - - 0.6
      - 0.65
      - 0.95
      - 1
    - - 0.7
      - 0.6
      - 0.85
      - 1
  latex_foam:
    class: compressible
    description: latex foam rubber
    young_modulus:
    - 8.0e3
    - 3.0e4
    yield_strain: 0
    density:
    - 60
    - 100
    damping:
    - 0.02
    - 0.05
    poisson: 0.25
    source: foam
    shapes:
      box: {}
      sphere: {}
      cylinder: {}
    colours:
    - - 0.95
      - 0.88
      - 0.7
      - 1
    - - 0.85
      - 0.3
      - 0.25
      - 1
  aluminium_foil:
    class: plastic
    description: heavy aluminium foil (8011-O, tray and lid stock)
    young_modulus:
    - 6.8e10
    - 7.0e10
    yield_strain:
    - 0.0004
    - 0.0006
    density: 2700
    damping: 0.01
    poisson: 0.33
    source: asm
    shapes:
      sheet:
        thickness:
        - 5.0e-05
        - 0.0001
    colours:
    - - 0.8
      - 0.81
      - 0.84
      - 1
    - - 0.72
      - 0.73
      - 0.76
      - 1
  aluminium_sheet:
    class: plastic
    description: soft aluminium sheet or wire (1100-O)
    young_modulus: 6.9e10
    yield_strain:
    - 0.0005
    - 0.0007
    density: 2700
    damping: 0.01
    poisson: 0.33
    source: asm
    shapes:
      sheet:
        thickness:
        - 0.0001
        - 0.0003
      disc:
        thickness:
        - 0.0001
        - 0.0003
      rod:
        diameter:
        - 0.002
        - 0.004
    colours:
    - - 0.78
      - 0.79
      - 0.82
      - 1
    - - 0.5
      - 0.2
      - 0.7
      - 1
    - - 0.15
      - 0.55
      - 0.25
      - 1
    - - 0.85
      - 0.65
      - 0.15
      - 1
  copper:
    class: plastic
    description: annealed copper wire or foil (C11000)
    young_modulus:
    - 1.15e11
    - 1.25e11
    yield_strain:
    - 0.0005
    - 0.0006
    density: 8960
    damping: 0.01
    poisson: 0.34
    source: asm
    shapes:
      rod:
        diameter:
        - 0.002
        - 0.003
      sheet:
        thickness:
        - 5.0e-05
        - 0.0002
    colours:
    - - 0.85
      - 0.5
      - 0.3
      - 1
    - - 0.75
      - 0.42
      - 0.25
      - 1
  lead:
    class: plastic
    description: lead wire or sheet
    young_modulus:
    - 1.4e10
    - 1.6e10
    yield_strain:
    - 0.0003
    - 0.0006
    density: 11340
    damping: 0.01
    poisson: 0.44
    source: asm
    shapes:
      rod:
        diameter:
        - 0.002
        - 0.005
      sheet:
        thickness:
        - 0.0003
        - 0.0008
    colours:
    - - 0.42
      - 0.43
      - 0.46
      - 1
    - - 0.55
      - 0.56
      - 0.58
      - 1
  paper:
    class: plastic
    description: paper and card (heavy craft paper to thin card)
    young_modulus:
    - 2.0e9
    - 6.0e9
    yield_strain:
    - 0.002
    - 0.004
    density:
    - 650
    - 850
    damping: 0.01
    poisson: 0.3
    source: paper
    shapes:
      sheet:
        thickness:
        - 0.0002
        - 0.0004
      disc:
        thickness:
        - 0.0002
        - 0.0004
    colours:
    - - 0.95
      - 0.95
      - 0.93
      - 1
    - - 0.95
      - 0.5
      - 0.12
      - 1
    - - 0.2
      - 0.45
      - 0.85
      - 1
    - - 0.6
      - 0.45
      - 0.3
      - 1
    - - 0.95
      - 0.85
      - 0.2
      - 1
  modelling_clay:
    class: plastic
    description: modelling clay (plasticine)
    young_modulus:
    - 1.0e5
    - 1.0e6
    yield_strain:
    - 0.005
    - 0.02
    density:
    - 1500
    - 1900
    damping: 0.002
    poisson: 0.4
    source: clay
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
      cone: {}
      rod:
        diameter:
        - 0.008
        - 0.015
    colours:
    - - 0.78
      - 0.13
      - 0.1
      - 1
    - - 0.15
      - 0.35
      - 0.8
      - 1
    - - 0.2
      - 0.6
      - 0.25
      - 1
    - - 0.95
      - 0.8
      - 0.15
      - 1
  play_dough:
    class: plastic
    description: play dough (salt dough)
    young_modulus:
    - 2.0e4
    - 1.5e5
    yield_strain:
    - 0.01
    - 0.04
    density:
    - 1200
    - 1500
    damping: 0.003
    poisson: 0.4
    source: clay
    shapes:
      box: {}
      cylinder: {}
      sphere: {}
    colours:
    - - 0.95
      - 0.95
      - 0.9
      - 1
    - - 0.9
      - 0.3
      - 0.55
      - 1
    - - 0.3
      - 0.7
      - 0.35
      - 1
    - - 0.95
      - 0.6
      - 0.15
      - 1
  putty:
    class: plastic
    description: glazing or poster putty
    young_modulus:
    - 1.0e5
    - 5.0e5
    yield_strain:
    - 0.005
    - 0.015
    density:
    - 1500
    - 2000
    damping: 0.004
    poisson: 0.4
    source: clay
    shapes:
      cylinder: {}
      box: {}
      sphere: {}
    colours:
    - - 0.94
      - 0.94
      - 0.92
      - 1
    - - 0.8
      - 0.72
      - 0.55
      - 1
    - - 0.55
      - 0.55
      - 0.6
      - 1
