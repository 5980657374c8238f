% The process modules (predicates.md section 5; the ICRA 2013 paper,
% section V.B and Table I): perform/1 hands an action designator to the
% module for its type, which changes the current world (the projection's
% world inside a projection), emits the events of Table I and advances the
% projection clock by a heuristic duration. Key points, not trajectories:
% the geometry comes from builtins/src/process_modules/keypoints.rs, every
% change is a backtrackable world predicate. Outside a projection the
% events and the clock do nothing, so a REPL user can try actions.
% Loaded after designators.pl, as library predicates.

%% projection_flag(?Name, ?Value)
% The process modules' durations and distances: the KB's
% projection_setting(Name, Value) fact where it has one (the KB's
% predicate, like robot_arm/4: not declared here, and shared by the
% engines of project_all/3 since the program is), else the default. Each
% default is a heuristic with its reason (predicates.md leaves the numbers
% open; the paper's clock asks only for "heuristics and random numbers"):
%   - base_speed (0.5 m/s): navigation time is linear in the distance
%     driven; the PR2 base can do 1 m/s, its navigation stack drives at
%     about half that in a kitchen.
%   - base_turn_speed (1.0 rad/s): time to turn on the spot, added to
%     the driving time (the PR2's default rotational limit).
%   - navigation_noise (0.1): the navigation time is multiplied by a
%     seeded uniform factor in [1 - 0.1, 1 + 0.1] (the paper's noise, so
%     that projections of one plan differ).
%   - keypoint_time (3.0 s): moving an arm to one key point; the paper
%     quotes 30 s and more for planning and executing an arm trajectory
%     on the robot, but key points need no motion planning, and a PR2 arm
%     moves between two poses in 2 to 4 s.
%   - gripper_time (1.0 s): closing or opening the gripper.
%   - manipulation_noise (0.2): seeded factor in [0.8, 1.2] on every
%     manipulation's time.
%   - perception_time (1.0 s): one perception, constant as in the paper
%     (a tabletop segmentation on the PR2 takes about a second).
%   - ptu_time (0.5 s): pointing the head (the PR2's pan-tilt unit turns
%     at several rad/s; half a second covers a large turn and settling).
%   - lift_height (0.10 m): how far to(lift) raises the held object.
% A setting that is not a non-negative number (a speed: positive) is
% domain_error(projection_setting, Name-Value), naming projection_flag/2.
projection_flag(N, V) :-
    '$pm_default_flag'(N, V0),
    (   current_predicate(projection_setting/2),
        projection_setting(N, V1)
    ->  (   number(V1),
            V1 >= 0,
            \+ ( V1 =:= 0, memberchk(N, [base_speed, base_turn_speed]) )
        ->  V = V1
        ;   throw(error(domain_error(projection_setting, N-V1), projection_flag/2))
        )
    ;   V = V0
    ).

'$pm_default_flag'(base_speed, 0.5).
'$pm_default_flag'(base_turn_speed, 1.0).
'$pm_default_flag'(navigation_noise, 0.1).
'$pm_default_flag'(keypoint_time, 3.0).
'$pm_default_flag'(gripper_time, 1.0).
'$pm_default_flag'(manipulation_noise, 0.2).
'$pm_default_flag'(perception_time, 1.0).
'$pm_default_flag'(ptu_time, 0.5).
'$pm_default_flag'(lift_height, 0.1).

%% perform(+ActionDesignator)
% Execute an action designator an(action, Props) (or a(action, Props))
% with the process module for its type:
%   - navigation: type(navigation), goal(L): the robot's base goes to L (a
%     pose, or a location designator, resolved); robot_state_changed.
%     Time: distance / base_speed + turn / base_turn_speed, with noise.
%   - manipulation: to(grasp), obj(O) [, arm(A)]: the first free arm with
%     an IK solution for a grasp of O's type puts its tool frame there
%     and O is attached to it (robot_state_changed, object_attached(O,
%     Link)); to(lift), obj(O): the held O goes up lift_height; to(put_down),
%     obj(O), at(L): the tool moves so that the held O is at L's position
%     (its orientation as carried), O is detached and set there
%     (robot_state_changed, object_detached(O, Link)), and the gripper
%     backs off 0.1 m along its approach, else up (robot_state_changed;
%     two key points); to(open), obj(Part)
%     [, distance(D)] and to(close), obj(Part): the joint that moves Part
%     goes to its upper limit (or by D) or its lower limit
%     (object_articulation_event(Part, Change)). Time: keypoint_time per
%     key point plus gripper_time, with noise.
%   - perception: to(perceive), obj(O): object_perceived(O, Sensor) when O
%     is visible/2 from the robot's camera now (Sensor its optical frame);
%     fails otherwise. Time: perception_time.
%   - pan-tilt: to(look_at), obj(O) or at(L): the head points at O or L
%     (look_at/2); robot_state_changed. Time: ptu_time.
% Every module emits action_started(Module, D) before and
% action_finished(Module, D) after (Module: navigation, manipulation,
% perception, ptu). An action that cannot be done (no IK solution, the
% head's limits) fails before any event; a perception that does not see
% O fails after its action_finished. robot(R) names the robot (default:
% the model of the KB's robot_arm/4, else pr2). Errors (naming
% perform/1): an unbound designator or property instantiation_error;
% a term that is no designator type_error(action_designator, D); an
% unknown or missing action type, or a missing property,
% domain_error(action_designator, D); a goal/1 or at/1 that is neither a
% pose nor a(location, Props) type_error(location, L), a malformed pose
% type_error(pose, P); to(put_down) or to(lift) of an object no arm holds
% existence_error(object_in_hand, O); to(open) of a part that no joint
% moves domain_error(articulated_part, P), of an object type_error(link, O).
perform(D) :-
    '$pm_props'(D, Ps),
    '$pm_action'(Ps, D, Action),
    '$pm_robot'(Ps, R),
    '$pm_run'(Action, R, Ps, D).

'$pm_props'(D, _) :-
    var(D),
    !,
    throw(error(instantiation_error, perform/1)).
'$pm_props'(D, Ps) :-
    (   ( D = an(action, Ps0) ; D = a(action, Ps0) )
    ->  true
    ;   throw(error(type_error(action_designator, D), perform/1))
    ),
    (   var(Ps0)
    ->  throw(error(instantiation_error, perform/1))
    ;   is_list(Ps0)
    ->  Ps = Ps0
    ;   throw(error(type_error(list, Ps0), perform/1))
    ),
    (   '$world_member'(P, Ps),
        var(P)
    ->  throw(error(instantiation_error, perform/1))
    ;   true
    ).

% The action: exactly one type(navigation) or to(Verb) of the known ones.
'$pm_action'(Ps, D, A) :-
    findall(A0, ( '$world_member'(P, Ps), '$pm_verb'(P, A0) ), As),
    (   As = [A1]
    ->  A = A1
    ;   throw(error(domain_error(action_designator, D), perform/1))
    ).

'$pm_verb'(type(T), navigate) :- T == navigation.
'$pm_verb'(to(V), V) :-
    nonvar(V),
    memberchk(V, [grasp, lift, put_down, open, close, perceive, look_at]).

'$pm_robot'(Ps, R) :-
    (   memberchk(robot(R0), Ps)
    ->  R = R0
    ;   '$pm_default_robot'(R)
    ).

%% '$pm_default_robot'(-Robot)
% The robot of the KB's robot_arm/4 facts that is loaded, else pr2.
'$pm_default_robot'(R) :-
    (   current_predicate(robot_arm/4),
        robot_arm(R0, _, _, _),
        '$objects'(L),
        memberchk(R0, L)
    ->  R = R0
    ;   R = pr2
    ).

% A property that the action needs.
'$pm_prop'(P, Ps, D) :-
    (   memberchk(P, Ps)
    ->  true
    ;   throw(error(domain_error(action_designator, D), perform/1))
    ).

% An object property's value: bound.
'$pm_obj'(Ps, D, O) :-
    '$pm_prop'(obj(O), Ps, D),
    (   var(O)
    ->  throw(error(instantiation_error, perform/1))
    ;   true
    ).

% A location: a pose (checked), or a location designator (resolved, on
% backtracking its next solution); anything else type_error(location, L).
'$pm_pose'(L, _) :-
    var(L),
    !,
    throw(error(instantiation_error, perform/1)).
'$pm_pose'(L, P) :-
    (   L = pose(_, _)
    ->  (   catch(pose_xyz_yaw(L, _, _, _, _), error(_, _), fail)
        ->  P = L
        ;   throw(error(type_error(pose, L), perform/1))
        )
    ;   L = a(location, _)
    ->  resolve(L, P)
    ;   throw(error(type_error(location, L), perform/1))
    ).

% The duration of an action: Nominal seconds times a seeded factor in
% [1 - Noise, 1 + Noise] (the noise flag named).
'$pm_duration'(Nominal, NoiseFlag, T) :-
    projection_flag(NoiseFlag, N),
    U is random_float,
    T is max(0.0, Nominal * (1 + N * (2 * U - 1))).

'$pm_manipulation_time'(KeyPoints, Gripper, T) :-
    projection_flag(keypoint_time, K),
    projection_flag(gripper_time, G),
    Nominal is KeyPoints * K + Gripper * G,
    '$pm_duration'(Nominal, manipulation_noise, T).

% Run a module: the events before, the time, the change, the events after.
'$pm_act'(Module, D, T, Change) :-
    '$pm_emit'(action_started(Module, D)),
    '$pm_advance'(T),
    call(Change),
    '$pm_emit'(action_finished(Module, D)).

'$pm_run'(navigate, R, Ps, D) :-
    '$pm_prop'(goal(L), Ps, D),
    '$pm_pose'(L, P),
    object_pose(R, P0),
    '$pm_drive_time'(P0, P, T),
    '$pm_act'(navigation, D, T,
              ( assert_pose(R, P),
                '$pm_emit'(robot_state_changed) )).
'$pm_run'(grasp, R, Ps, D) :-
    '$pm_obj'(Ps, D, O),
    '$pm_arms'(R, Ps, Arms),
    catch(object_type(O, Ty), error(E, _), throw(error(E, perform/1))),
    '$reach_grasps'(Ty, Gs, O, perform/1),
    '$pm_grasp'(R, O, Arms, Gs, grasp(_, Tool, _, Js), perform/1),
    '$pm_manipulation_time'(1, 1, T),
    '$pm_act'(manipulation, D, T,
              ( '$pm_set_joints'(R, Js),
                '$pm_emit'(robot_state_changed),
                attach(O, R, Tool),
                '$pm_emit'(object_attached(O, Tool)) )).
'$pm_run'(lift, R, Ps, D) :-
    '$pm_obj'(Ps, D, O),
    '$pm_holding'(R, O, Arms, Arm, _),
    projection_flag(lift_height, H),
    '$pm_move_tool'(R, Arms, Arm, [0.0, 0.0, H], Js, perform/1),
    '$pm_manipulation_time'(1, 0, T),
    '$pm_act'(manipulation, D, T,
              ( '$pm_set_joints'(R, Js),
                '$pm_emit'(robot_state_changed) )).
'$pm_run'(put_down, R, Ps, D) :-
    '$pm_obj'(Ps, D, O),
    '$pm_prop'(at(L), Ps, D),
    '$pm_pose'(L, pose([X, Y, Z], _)),
    '$pm_holding'(R, O, Arms, Arm, Tool),
    object_pose(O, pose([X0, Y0, Z0], Q0)),
    DX is X - X0, DY is Y - Y0, DZ is Z - Z0,
    '$pm_move_tool'(R, Arms, Arm, [DX, DY, DZ], Js, perform/1),
    '$pm_manipulation_time'(2, 1, T),
    '$pm_act'(manipulation, D, T,
              ( '$pm_set_joints'(R, Js),
                '$pm_emit'(robot_state_changed),
                detach(O),
                assert_pose(O, pose([X, Y, Z], Q0)),
                '$pm_emit'(object_detached(O, Tool)),
                '$pm_retreat'(R, Arms, Arm) )).

% The put-down's second key point: the open gripper backs off along its
% approach by the pre-grasp distance (0.1 m, kb/grasps.pl), else goes up
% as far; where the arm can do neither it stays (the object is released
% either way).
'$pm_retreat'(R, Arms, Arm) :-
    (   (   '$pm_move_tool'(R, Arms, Arm, tool([-0.1, 0.0, 0.0]), Js, perform/1)
        ;   '$pm_move_tool'(R, Arms, Arm, [0.0, 0.0, 0.1], Js, perform/1)
        )
    ->  '$pm_set_joints'(R, Js),
        '$pm_emit'(robot_state_changed)
    ;   true
    ).
'$pm_run'(open, R, Ps, D) :-
    '$pm_articulate'(open, R, Ps, D).
'$pm_run'(close, R, Ps, D) :-
    '$pm_articulate'(close, R, Ps, D).
'$pm_run'(perceive, R, Ps, D) :-
    '$pm_obj'(Ps, D, O),
    '$reach_camera'(R, camera(_, Sensor)),
    projection_flag(perception_time, T),
    '$pm_emit'(action_started(perception, D)),
    '$pm_advance'(T),
    % Seen at the end of the perception's time: in par/1, what another
    % branch did meanwhile is in the world by then.
    catch(( visible(R, O) -> Seen = true ; Seen = false ),
          error(E, _), throw(error(E, perform/1))),
    (   Seen == true
    ->  '$pm_emit'(object_perceived(O, Sensor))
    ;   true
    ),
    '$pm_emit'(action_finished(perception, D)),
    Seen == true.
'$pm_run'(look_at, R, Ps, D) :-
    (   memberchk(obj(X), Ps)
    ->  true
    ;   '$pm_prop'(at(X), Ps, D)
    ),
    (   X = pose(_, _)
    ->  '$pm_pose'(X, Target)
    ;   atom(X)
    ->  Target = X
    ;   X = link(_, _)
    ->  Target = X
    ;   '$pm_pose'(X, Target)
    ),
    catch(\+ \+ look_at(R, Target), error(E, _), throw(error(E, perform/1))),
    projection_flag(ptu_time, T),
    '$pm_act'(ptu, D, T,
              ( look_at(R, Target),
                '$pm_emit'(robot_state_changed) )).

% The robot's arms (robot_arm/4, or the PR2's), or the one arm(A) names.
'$pm_arms'(R, Ps, Arms) :-
    '$reach_arms'(R, Arms0),
    (   memberchk(arm(A), Ps)
    ->  findall(arm(A, B, T), '$world_member'(arm(A, B, T), Arms0), Arms)
    ;   Arms = Arms0
    ).

% The arm that holds O, and its tool frame.
'$pm_holding'(R, O, Arms, Arm, Tool) :-
    '$reach_arms'(R, Arms),
    (   '$pm_held'(R, O, Arms, Arm, perform/1)
    ->  memberchk(arm(Arm, _, Tool), Arms)
    ;   throw(error(existence_error(object_in_hand, O), perform/1))
    ).

% Driving time from base pose P0 to P: straight-line distance at
% base_speed plus the turn at base_turn_speed, with navigation_noise.
'$pm_drive_time'(P0, P, T) :-
    pose_xyz_yaw(P0, X0, Y0, _, A0),
    pose_xyz_yaw(P, X, Y, _, A),
    projection_flag(base_speed, V),
    projection_flag(base_turn_speed, W),
    Dist is sqrt((X - X0) ** 2 + (Y - Y0) ** 2),
    Turn is abs(atan2(sin(A - A0), cos(A - A0))),
    Nominal is Dist / V + Turn / W,
    '$pm_duration'(Nominal, navigation_noise, T).

% to(open) and to(close): the part's joint to a limit (or by distance(D)).
'$pm_articulate'(How, _, Ps, D) :-
    '$pm_obj'(Ps, D, Part),
    '$pm_articulation'(Part, M, J, Lo, Hi, V0, perform/1),
    (   How == open,
        memberchk(distance(Dist), Ps)
    ->  (   number(Dist)
        ->  V is min(Hi, max(Lo, V0 + Dist))
        ;   throw(error(type_error(number, Dist), perform/1))
        )
    ;   How == open
    ->  V = Hi
    ;   V = Lo
    ),
    Change is V - V0,
    '$pm_manipulation_time'(2, 1, T),
    '$pm_act'(manipulation, D, T,
              ( assert_joint_state(M, J, V),
                '$pm_emit'(object_articulation_event(Part, Change)) )).
