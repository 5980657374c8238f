/*  kb/objects.pl -- household objects: their shapes, sizes and masses.

    Each object type is modelled as one primitive shape (the world contract's terms:
    box(SX, SY, SZ) with full extents, cylinder(Radius, Height) with its axis along z,
    sphere(Radius); metres and kilograms). A primitive's frame is at its centre, so an
    object standing upright on a surface at height Z has its centre at Z + Height/2
    (resting_pose/6 does that sum).

    Sizes are those of ordinary kitchenware, cross-checked with the bounding boxes of the
    scanned models in ../shared/data/objects (measured from the STL files):
      cup     jeroen_cup.stl 0.070 x 0.070 x 0.160 (a tall cup); cram/mug.stl body
              0.083 diameter x 0.096 high. Ours: a 0.08 m diameter, 0.10 m high cup.
      plate   cram/plate.stl 0.257 diameter x 0.022. Ours: 0.24 x 0.02.
      bowl    bowl.stl 0.140 x 0.139 x 0.067; cram/bowl.stl 0.129 x 0.060.
              Ours: 0.14 diameter x 0.065.
      milk    milk.stl 0.064 x 0.065 x 0.194 (a 1 l carton). Ours: 0.07 x 0.07 x 0.20.
      cereal  breakfast_cereal.stl 0.148 x 0.058 x 0.224 (a small box). Ours: a 375 g
              box, 0.06 x 0.19 x 0.29 (the thin side along x).
      spoon   spoon.stl 0.217 x 0.046 x 0.019. Ours: a table spoon as a thin box.
    Masses: ceramic cup 0.25 kg, plate 0.4 kg, bowl 0.3 kg; a litre of milk 1 kg; a
    cereal box 0.4 kg; a steel spoon 0.05 kg.

    Grasps (front, left_side, right_side, top by type), the robot's arms and its camera
    for the reaching predicates are in grasps.pl, loaded here.
*/

:- ensure_loaded(grasps).

%!  object_model(?Type, ?Shape, ?Options) is nondet.
%
%   Type is modelled as Shape, spawned with Options (spawn/5 options: mass(Kg),
%   color(R, G, B), friction(F), static(true)).

object_model(cup,    cylinder(0.04, 0.10),  [mass(0.25), color(0.9, 0.9, 0.9)]).
object_model(plate,  cylinder(0.12, 0.02),  [mass(0.4),  color(0.95, 0.95, 0.88)]).
object_model(bowl,   cylinder(0.07, 0.065), [mass(0.3),  color(0.8, 0.3, 0.2)]).
object_model(milk,   box(0.07, 0.07, 0.20), [mass(1.0),  color(0.95, 0.95, 1.0)]).
object_model(cereal, box(0.06, 0.19, 0.29), [mass(0.4),  color(0.9, 0.6, 0.1)]).
object_model(spoon,  box(0.17, 0.035, 0.012), [mass(0.05), color(0.75, 0.75, 0.78)]).

%!  object_height(?Type, -Height) is nondet.
%
%   The height of an upright object of Type.

object_height(Type, Height) :-
    object_model(Type, Shape, _),
    shape_height(Shape, Height).

%!  shape_height(+Shape, -Height) is semidet.
%
%   The z extent of a primitive shape in its own frame.

shape_height(box(_, _, Height), Height).
shape_height(cylinder(_, Height), Height).
shape_height(sphere(Radius), Height) :-
    Height is 2 * Radius.

%!  spawn_object(+Name, +Type, +Pose) is det.
%
%   Spawn an object called Name of the modelled Type at Pose (the pose of its
%   centre). An unknown Type raises existence_error(object_model, Type).

spawn_object(Name, Type, Pose) :-
    (   object_model(Type, Shape, Options)
    ->  spawn(Name, Type, Shape, Pose, Options)
    ;   throw(error(existence_error(object_model, Type), spawn_object/3))
    ).

%!  resting_pose(+Type, +X, +Y, +SurfaceZ, +Yaw, -Pose) is det.
%
%   Pose is the pose of an upright object of Type standing on a horizontal surface whose
%   top is at height SurfaceZ, its centre above (X, Y), turned by Yaw radians about z:
%   its bottom is exactly on the surface.

resting_pose(Type, X, Y, SurfaceZ, Yaw, pose([X, Y, Z], [0.0, 0.0, QZ, QW])) :-
    object_height(Type, Height),
    !,
    Z is SurfaceZ + Height / 2,
    QZ is sin(Yaw / 2),
    QW is cos(Yaw / 2).

%!  spawn_object_on(+Name, +Type, +X, +Y, +SurfaceZ) is det.
%
%   Spawn Name of Type standing upright (yaw 0) on a surface at height SurfaceZ.

spawn_object_on(Name, Type, X, Y, SurfaceZ) :-
    (   resting_pose(Type, X, Y, SurfaceZ, 0, Pose)
    ->  spawn_object(Name, Type, Pose)
    ;   throw(error(existence_error(object_model, Type), spawn_object_on/5))
    ).
