% Reaching without a grasp table (no kb/grasps.pl): grasps are derived
% from each object's shape (builtins/WORLD.md, "Derived grasps"), said once
% per type; a type's declared grasp/4 facts override them. The kb PR2 at
% the origin facing +x, a table in front of it.
:- dynamic grasp/4.
:- load_urdf('../../kb/models/pr2.urdf', pr2, pose([0, 0, 0], [0, 0, 0, 1])).
:- spawn(table, table, box(0.6, 1.2, 0.75), pose([0.85, 0, 0.375], [0, 0, 0, 1]),
         [static(true)]).
% A mug (narrow: front, sides and top), a tall wide box (top only), a
% plate (top only), a ball (top only).
:- spawn(mug, mug, cylinder(0.04, 0.1), pose([0.7, 0.2, 0.8], [0, 0, 0, 1])).
:- spawn(box1, crate, box(0.06, 0.19, 0.2), pose([0.7, -0.25, 0.85], [0, 0, 0, 1])).
:- spawn(plate, dish, cylinder(0.12, 0.02), pose([0.75, 0.0, 0.76], [0, 0, 0, 1])).
:- spawn(ball, ball, sphere(0.03), pose([0.65, 0.45, 0.78], [0, 0, 0, 1])).
