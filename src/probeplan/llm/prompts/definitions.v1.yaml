# The definitions D that the prompts give the model, in our own words.
# Shapes must cover exactly model.SHAPES and primitives exactly model.Primitive (checked by the tests);
# property meanings come from model.PROPERTY_MEANINGS so every part of the project uses one wording.
dimensions:
  1D: "long and thin, so that only its length matters: a stick, a cable, a wire, a pencil"
  2D: "flat, with a length and a width but a thickness that hardly shows: a sheet, a cloth, a film"
  3D: "with a clear height as well as a length and a width: a block, a can, a sponge, a ball"
shapes:
  1D:
    line: "a thin, roughly straight piece with two free ends; anything that closes around an empty middle is not a line"
  2D:
    circle: "a flat piece with a round outline, every edge point the same distance from its middle"
    rectangle: "a flat piece with four straight sides meeting at right angles, opposite sides of equal length"
    triangle: "a flat piece with three straight sides"
    polygon: "a flat piece with five or more straight sides, such as a pentagon or a hexagon"
    loop: "a flat, closed band or ring around an empty middle"
  3D:
    sphere: "a ball: every point of its surface the same distance from its centre"
    cube: "a box whose six faces are equal squares"
    cuboid: "a box whose six faces are rectangles (a block, a brick)"
    pyramid: "a polygonal base with triangular faces rising to one tip"
    cylinder: "two equal circular ends joined by one curved side (a can, a roll, a puck)"
    cone: "a circular base narrowing to one tip"
    polyhedron: "a solid with flat polygonal faces and straight edges that is not one of the shapes above"
irreversibility: >-
  These properties are about packing, not materials science. What matters is whether a deformation
  can be undone: an object that bends, folds or squashes and then returns to its old shape is
  bendable, foldable or compressible; one that keeps the new shape (a crease, a kink, a dent)
  is plastic, whatever it is made of.
irreversibility_examples:
  - "A towel folds and lies flat again when unfolded: foldable. A sheet of aluminium foil also folds, but keeps its creases: plastic."
  - "A foam ball squeezes and springs back: compressible. A lump of dough squeezes and stays flat: plastic."
  - "A rubber hose bends and straightens again: bendable. A piece of soft copper wire stays bent: plastic."
primitives:
  pick: "lift one object that is not yet in the bin; the hand must be empty before, and holds the object after"
  place: "put the object the hand holds into the bin; the hand is empty after"
  bend: "bend a 1D bendable object lying outside the bin; the hand is empty before and after"
  fold: "fold a 2D foldable object lying outside the bin; the hand is empty before and after"
  push: "press a 3D compressible object down inside the bin; the hand is empty before and after"
