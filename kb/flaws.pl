/*  kb/flaws.pl -- behaviour flaws on projected timelines (Mösenlechner & Beetz, ICRA 2013,
    section VI), and the choice of the best of several projections.

    A flaw is a logical condition over a timeline's task tree and its stored worlds that
    a plan should avoid. The paper writes object_occluded and object_blocking over Task,
    TaskGoal, TaskStatus, TaskEnd and Holds; they are written here as it writes them, over
    the implicit timeline of with_timeline/2 (the timeline library: task/1, task_goal/2,
    task_status/2, task_start/2, task_end/2, subtask/2, holds/2, occurs/2). Inside holds/2
    a world predicate with its world unbound is proved in the world stored at that time.

        ?- project(scenario_plan, [seed(3)], TL), flaws(TL, Fs), plan_cost(TL, C).

    Severity is the flaw's share of plan_cost/2, a number: the critical flaws (the plan
    will probably fail) weigh far more than the quality measures (how far the robot drove,
    how long it took), so that the cheapest timeline has no critical flaw when any has
    none, and among those drives and works least.
*/

:- dynamic flaw_robot/1.

%!  flaw_robot(?Robot) is det.
%
%   The robot whose camera and arms the flaws ask about.

flaw_robot(pr2).

%!  flaw_weight(?Name, ?Weight) is nondet.
%
%   What one flaw of each kind costs: an occluded object (critical: its perception will
%   fail) 100; a failed top-level task (the plan did not do its job) 1000; an object
%   blocking a grasp (a quality measure: harder motion planning, per the paper) 10;
%   driving 1 per metre; execution time 0.1 per second (a metre at the PR2's 0.5 m/s is
%   2 s, so time and distance count about the same).

flaw_weight(object_occluded, 100).
flaw_weight(task_failed, 1000).
flaw_weight(object_blocking, 10).
flaw_weight(driving_distance, 1).
flaw_weight(execution_time, 0.1).

%!  flaw(?Name, ?Severity, ?Bindings) is nondet.
%
%   A flaw Name of the implicit timeline (with_timeline/2), with its Severity and the
%   Bindings that say where it is:
%
%     - object_occluded, [object(O1), occluder(O2), time(T)]: O2 was put down by a
%       task that succeeded and ended at T, and at T it occludes, from the robot's
%       camera, the object O1 that a perceive task started at T or later is to
%       perceive (the paper's definition, with its "an object that is to be
%       perceived later" written out, so that no render is spent on perceptions
%       that were over before the put-down; it does not need the perception to
%       fail);
%     - object_blocking, [object(O), blockers(Bs)]: while a task achieved
%       object_in_hand(O), the robot's reaching configurations for O ran into the
%       objects Bs (blocking/4's blockers that are objects: a link of the kitchen,
%       like the counter's carcass under the worktop that some grasp of a cup on the
%       counter reaches past, is the map, not something a plan put in the way);
%     - task_failed, [task(T), goal(G)]: a top-level task failed;
%     - driving_distance, [metres(D)]: the base drove D metres in all (straight lines
%       between the poses where navigations ended);
%     - execution_time, [seconds(S)]: the last event is at S.

flaw(object_occluded, Severity, [object(O1), occluder(O2), time(T)]) :-
    flaw_weight(object_occluded, Severity),
    flaw_robot(R),
    task(Task2),
    task_goal(Task2, achieve(object_placed_at(O2, _Location))),
    task_status(Task2, succeeded),
    task_end(Task2, T),
    task(Task1),
    task_goal(Task1, perceive(O1)),
    O1 \== O2,
    task_start(Task1, T1),
    T1 >= T,
    holds(occluding(_W, R, O1, O2), at(T)).
flaw(object_blocking, Severity, [object(O), blockers(Blockers)]) :-
    flaw_weight(object_blocking, Severity),
    flaw_robot(R),
    task(Task),
    task_goal(Task, achieve(object_in_hand(O))),
    task_start(Task, Ts),
    task_end(Task, Te),
    holds(blocking(_W, R, O, All), during(Ts, Te)),
    include(atom, All, Blockers),
    Blockers \== [].
flaw(task_failed, Severity, [task(Task), goal(Goal)]) :-
    flaw_weight(task_failed, Severity),
    task(Task),
    \+ subtask(_, Task),
    task_status(Task, failed),
    task_goal(Task, Goal).
flaw(driving_distance, Severity, [metres(D)]) :-
    findall(T, occurs(action_finished(navigation, _), T), Ts),
    Ts \== [],
    findall(P, ( member(T, [0|Ts]), holds(robot_at(P), at(T)) ), Ps),
    path_length(Ps, 0.0, D0),
    D is round(D0 * 1000) / 1000,
    flaw_weight(driving_distance, W),
    Severity is round(W * D * 1000) / 1000.
flaw(execution_time, Severity, [seconds(S)]) :-
    findall(T, occurs(_, T), Ts),
    max_list(Ts, S0),
    S0 > 0,
    S is round(S0 * 1000) / 1000,
    flaw_weight(execution_time, W),
    Severity is round(W * S * 1000) / 1000.

%   path_length(+Poses, +Acc, -Metres): the length of the polyline through the poses'
%   horizontal positions.

path_length([P, Q|Ps], Acc, D) :-
    !,
    pose_xyz_yaw(P, X0, Y0, _, _),
    pose_xyz_yaw(Q, X1, Y1, _, _),
    Acc1 is Acc + sqrt((X1 - X0) ** 2 + (Y1 - Y0) ** 2),
    path_length([Q|Ps], Acc1, D).
path_length(_, D, D).

%!  flaws(+Timeline, -Flaws) is det.
%
%   Flaws is the sorted list of flaw(Name, Severity, Bindings) terms of Timeline, each
%   once (a blocking seen at several events of one pick-up is one flaw).

flaws(TL, Flaws) :-
    findall(flaw(N, S, B), with_timeline(TL, flaw(N, S, B)), L),
    sort(L, Flaws).

%!  plan_cost(+Timeline, -Cost) is det.
%
%   Cost is the sum of the severities of Timeline's flaws (0 for none).

plan_cost(TL, Cost) :-
    flaws(TL, Flaws),
    foldl(add_severity, Flaws, 0, Cost).

add_severity(flaw(_, S, _), C0, C) :-
    C is C0 + S.

%!  best_projection(:Plan, +N, -Best) is det.
%
%   Project Plan N times in parallel (project_all/3, a seed each), and make Best the
%   timeline with the lowest plan_cost/2 (the first of equal ones). The location
%   designator solutions resolved on Best are kept (set_preferred_solutions/1), so that
%   resolving the same designators again, as the real run does, gives them first.

best_projection(Plan, N, Best) :-
    project_all(Plan, N, TLs),
    findall(C-I-TL, ( nth1(I, TLs, TL), plan_cost(TL, C) ), Scored),
    keysort(Scored, [_-_-Best|_]),
    timeline_designators(Best, Pairs),
    set_preferred_solutions(Pairs).
