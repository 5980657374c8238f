% The PyBullet anchor's small scene, written the way a KB writes it: a
% static table, a cup set exactly on the middle of its top face, a ball in
% the air; and round places beside it (issue 9, item 0).
:- spawn(table, table, box(1.0, 0.8, 0.75), pose([0, 0, 0.375], [0, 0, 0, 1]),
         [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1]),
         [mass(0.2)]).
:- spawn(ball, ball, sphere(0.05), pose([0.3, 0, 1.5], [0, 0, 0, 1]),
         [mass(0.1)]).
:- spawn(carton, box, box(0.06, 0.06, 0.3), pose([-0.3, 0.2, 0.9], [0, 0, 0, 1])).
