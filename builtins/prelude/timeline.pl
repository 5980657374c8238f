% Timelines and projection (predicates.md section 5): project/2,3, the
% task tree (with_task/2 and its relations), par/1, with_timeline/2 and the
% occasions loc/2, object_in_hand/1, robot_at/1. holds/2,3, holds_tt/3,
% occurs/2,3, project_all/3,4 and the exports are natives
% (builtins/src/timeline/, builtins/src/projection/).

%% project(:Plan, -Timeline)
% Run Plan in projection mode on a private copy of the current world and
% record its timeline: events with the world after each, the task tree,
% the designator solutions. The world asked about is never changed. The
% plan runs once, as the root task top_level(Plan); if it fails or raises,
% that is recorded on the task tree and project/2 still gives the timeline.
project(Plan, TL) :-
    '$callable'(Plan, project/2),
    project(Plan, [], TL).

%% project(:Plan, +Options, -Timeline)
% project/2 with options: seed(N) runs the projection on a generator of
% its own seeded with N (the caller's is untouched); world(W) projects from
% world W instead of the current world.
project(Plan, Opts, TL) :-
    '$callable'(Plan, project/3),
    '$project_options'(Opts, W, Seed),
    world_copy(W, W1),
    '$timeline_new'(W1, TL),
    '$projection_enter'(TL, Seed),
    (   catch(with_world(W1, with_task(top_level(Plan), Plan)), _, true)
    ->  true
    ;   true
    ),
    '$projection_exit'.

%% with_task(+Goal, :Body)
% Run Body once as a task of the task tree, recording its goal, parent,
% start and end times, status (succeeded, failed; evaporated when the
% projection or its par/1 ended without it) and error. A failure or
% exception is recorded, then passed on. Outside a projection it is
% once(Body).
with_task(Goal, Body) :-
    '$callable'(Body, with_task/2),
    '$task_begin'(Goal, Id),
    (   catch(Body, E, '$task_raised'(Id, E))
    ->  '$task_end'(Id, succeeded, none)
    ;   '$task_end'(Id, failed, none),
        fail
    ).

'$task_raised'(Id, E) :-
    (   E == '$par_aborted'
    ->  '$task_end'(Id, evaporated, none)
    ;   '$task_end'(Id, failed, E)
    ),
    throw(E).

%% par(+Goals)
% Run the goals of the list Goals concurrently in projection time: each
% branch runs in turn until it advances its clock, the one with the
% smallest clock first, so a branch sees what the others did before its
% time and never after. Their tasks are subtasks of the par task; the
% clock goes on from the latest branch. If a branch fails or raises, the
% others stop at their next clock step (their tasks evaporate) and par/1
% fails or raises. Outside a projection the goals run in sequence.
par(Goals) :-
    '$par_goals'(Goals),
    (   projection_time(_)
    ->  with_task(par, '$par'(Goals))
    ;   '$par_sequence'(Goals)
    ).

'$par_goals'(Goals) :-
    (   var(Goals)
    ->  throw(error(instantiation_error, par/1))
    ;   is_list(Goals)
    ->  true
    ;   throw(error(type_error(list, Goals), par/1))
    ),
    forall(member(G, Goals), '$callable'(G, par/1)).

'$par_sequence'([]).
'$par_sequence'([G|Gs]) :- once(G), '$par_sequence'(Gs).

%% with_timeline(+TL, :Goal)
% Run Goal with TL as the implicit timeline of holds/2, occurs/2 and the
% task relations of arity one less.
with_timeline(TL, G) :-
    '$implicit_timeline'(Old),
    '$set_implicit_timeline'(TL),
    call(G),
    '$set_implicit_timeline'(Old).

'$holds_at'(S, W, G) :-
    '$with_seed'(S, with_world(W, G)).

'$holds_during'(SWs, G) :-
    member(S-W, SWs),
    '$with_seed'(S, with_world(W, G)).

'$holds_throughout'([S-W|SWs], G) :-
    '$with_seed'(S, with_world(W, G)),
    forall(member(S1-V, SWs), '$with_seed'(S1, with_world(V, G))).

% '$with_seed'(+Seed, :Goal): Goal draws its random choices from a
% generator seeded with Seed; the caller's generator is back after each
% answer, on failure and on an exception ('$rng_set'/1 is undone on
% backtracking, so a retry of Goal finds Goal's own stream again).
'$with_seed'(S, G) :-
    '$rng_state'(Outer),
    '$rng_set'(seed(S)),
    call(G),
    '$rng_set'(Outer).

'$implicit'(PI, TL) :-
    '$implicit_timeline'(N),
    (   N >= 0
    ->  TL = '$timeline'(N)
    ;   throw(error(existence_error(timeline, implicit), PI))
    ).

'$task_record'(TL, R) :-
    R = task(Id, _, _, _, _, _, _),
    (   nonvar(Id)
    ->  '$task'(TL, Id, R)
    ;   '$tasks'(TL, L),
        member(R, L)
    ).

%% task(?Task)
% As the next, over the implicit timeline (with_timeline/2).
%% task(?Task, +TL)
% Task is a task of the timeline's task tree ('$task'(N), in start order).
task(T) :- '$implicit'(task/1, TL), task(T, TL).
task(T, TL) :- '$task_record'(TL, task(T, _, _, _, _, _, _)).

%% task_goal(?Task, ?Goal)
% As the next, over the implicit timeline (with_timeline/2).
%% task_goal(?Task, ?Goal, +TL)
% Goal is the goal with_task/2 recorded for Task.
task_goal(T, G) :- '$implicit'(task_goal/2, TL), task_goal(T, G, TL).
task_goal(T, G, TL) :- '$task_record'(TL, task(T, G, _, _, _, _, _)).

%% task_status(?Task, ?Status)
% As the next, over the implicit timeline (with_timeline/2).
%% task_status(?Task, ?Status, +TL)
% Status is succeeded, failed or evaporated.
task_status(T, S) :- '$implicit'(task_status/2, TL), task_status(T, S, TL).
task_status(T, S, TL) :- '$task_record'(TL, task(T, _, _, _, _, S, _)).

%% task_start(?Task, ?T)
% As the next, over the implicit timeline (with_timeline/2).
%% task_start(?Task, ?T, +TL)
% Task started at projection time T.
task_start(T, S) :- '$implicit'(task_start/2, TL), task_start(T, S, TL).
task_start(T, S, TL) :- '$task_record'(TL, task(T, _, _, S, _, _, _)).

%% task_end(?Task, ?T)
% As the next, over the implicit timeline (with_timeline/2).
%% task_end(?Task, ?T, +TL)
% Task ended (succeeded, failed or evaporated) at projection time T.
task_end(T, E) :- '$implicit'(task_end/2, TL), task_end(T, E, TL).
task_end(T, E, TL) :- '$task_record'(TL, task(T, _, _, _, E, _, _)).

%% subtask(?Parent, ?Child)
% As the next, over the implicit timeline (with_timeline/2).
%% subtask(?Parent, ?Child, +TL)
% Child is a task started inside Parent (a par/1 branch's inside the par).
subtask(P, C) :- '$implicit'(subtask/2, TL), subtask(P, C, TL).
subtask(P, C, TL) :-
    '$task_record'(TL, task(C, _, P, _, _, _, _)),
    P \== none.

%% task_error(?Task, ?Error)
% As the next, over the implicit timeline (with_timeline/2).
%% task_error(?Task, ?Error, +TL)
% The error a failed task raised (tasks that failed without one have none).
task_error(T, E) :- '$implicit'(task_error/2, TL), task_error(T, E, TL).
task_error(T, E, TL) :-
    '$task_record'(TL, task(T, _, _, _, _, _, E)),
    E \== none.

%% loc(?Object, ?Pose)
% Object is at Pose in the current world (inside holds, the stored one).
loc(O, P) :-
    (   var(O)
    ->  object(O)
    ;   true
    ),
    object_pose(O, P).

'$robots'(Rs) :-
    (   current_predicate(robot_arm/4)
    ->  findall(R, robot_arm(R, _, _, _), Rs0),
        sort(Rs0, Rs)
    ;   Rs = []
    ).

%% object_in_hand(?Object)
% Object is attached to a link of a robot (a model that robot_arm/4
% names; any model when no robot_arm/4 facts are loaded).
object_in_hand(O) :-
    '$attachments'(L),
    '$robots'(Rs),
    member(O-link(R, _), L),
    (   Rs == []
    ->  true
    ;   memberchk(R, Rs)
    ).

%% robot_at(?Pose)
% The robot's base is at Pose (the first robot robot_arm/4 names).
robot_at(P) :-
    '$robots'([R|_]),
    object_pose(R, P).
