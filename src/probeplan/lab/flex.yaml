# The flex material model (material: {model: flex, ...}): resolution and numerical settings.
# Units: metres. Resolution is kept coarse on purpose: a probe with all its captures must
# finish within 5 s on a 2-core machine, and the cost grows with every vertex in contact.

sheet:                      # rectangles and discs: 2D shells with bending and stretching elasticity
  spacing: 0.05             # target distance between neighbouring vertices
  min_points: 3             # per side of a rectangle (an odd count, so a row of vertices lies on the fold line)
  max_points: 7
  min_radius: 0.0006        # collision half-thickness floor: thinner shells slip through contacts at a 2 ms step
  selfcollide: auto         # a folded sheet lies on itself

solid:                      # boxes, cylinders, cones, spheres: 3D solids
  # Target distance between surface vertices (collision and rendering mesh): under the pushing pad's radius
  # (1.8 cm), so the pad always rests on vertices. At 3 cm a 11 x 7 cm sponge's top had 4 x 3 vertices and the
  # pad sank 6 mm between them under a 12 N push.
  spacing: 0.015
  min_points: 2             # per box side
  max_points: 8
  ring_points: 12           # vertices around a cylinder, cone or sphere ring
  # The elastic degrees of freedom: a trilinear lattice of nodes over the bounding box, so the cost does
  # not grow with the mesh. Two cells across the footprint let the middle of the top dent under the pad.
  dof: trilinear
  cellcount: [1, 1, 1]
  radius: 0.001             # collision radius of the tetrahedra

contact:
  condim: 3
  # Contacts start to act this far out. A pad that arrives fast (a push's release first drives it back
  # toward full depth) is caught before it sinks into the light vertices; the object rests this high above
  # the table, too little to see.
  margin: 0.001

# Grasping a flex object: a closed gripper connects itself to every flex body (vertex, or lattice node)
# inside its fingers' reach, a box in the gripper's frame (centre and half sizes). A gripper whose reach
# holds none holds nothing.
grasp:
  top: {center: [0.0, 0.0, -0.004], half: [0.035, 0.15, 0.012]}      # fingers closing from above
  side: {center: [0.012, 0.0, 0.0], half: [0.032, 0.15, 0.012]}     # fingers pinching an edge from the side
