/*  kb/scenario.pl -- the scenario of Mösenlechner & Beetz, ICRA 2013: the PR2 carries
    the cup from the counter to the table, then the plate from the table to the counter.

        $ envision kb/scenario.pl
        ?- project(scenario_plan, [seed(1)], TL), flaws(TL, Fs).
        ?- best_projection(scenario_plan, 20, Best), plan_cost(Best, C).

    Where the cup goes on the table is a location designator; so is where the robot
    stands for each pick-up and put-down (process modules and plans: the world library's
    prelude, builtins/prelude/). A put-down location for the cup in front of the plate
    (cup_in_front_of_plate/1) makes a flawed plan: the cup occludes the plate when the
    robot looks at where it put it (object_occluded), or the arm reaching for the plate
    runs into it (object_blocking). best_projection/3 projects the plan N times with
    different seeds and keeps the designator solutions of the cheapest timeline
    (kb/flaws.pl), so that the real run, resolving the same designators, puts the cup
    where no flaw was seen.
*/

:- ensure_loaded(kitchen).
:- ensure_loaded(grasps).
:- ensure_loaded(flaws).

%!  cup_destination(-Location) is det.
%!  plate_destination(-Location) is det.
%
%   Where the cup and the plate are to go: anywhere on the table (the counter) where the
%   PR2 can reach them.

cup_destination(a(location, [on(table), for(cup), reachable_for(pr2)])).
plate_destination(a(location, [on(counter), for(plate), reachable_for(pr2)])).

%!  scenario_plan is semidet.
%
%   Carry the cup to the table, then the plate to the counter.

scenario_plan :-
    cup_destination(CupLocation),
    scenario_plan(CupLocation).

%!  scenario_plan(+CupLocation) is semidet.
%
%   As scenario_plan/0, with the cup's destination given: a location designator or a
%   pose.

scenario_plan(CupLocation) :-
    plate_destination(PlateLocation),
    achieve(loc(cup, CupLocation)),
    achieve(loc(plate, PlateLocation)).

%!  cup_in_front_of_plate(-Pose) is det.
%
%   A put-down pose for the cup on the table just west of the plate (the side the robot
%   comes from, the room's middle): the cup's centre 0.18 m from the plate's, 2 cm of
%   table between their rims (plate radius 0.12 m, cup 0.04 m), standing on the table
%   top (z = 0.75 + 0.05 + 0.0005, as poses_on/3 places it).

cup_in_front_of_plate(pose([X, Y, 0.8005], [0.0, 0.0, 0.0, 1.0])) :-
    object_pose(plate, pose([PX, Y, _], _)),
    X is PX - 0.18.
