% The reaching predicates (predicates.md sections 3 and 4) over the natives
% of builtins/src/reaching/predicates.rs. The KB's grasp/4, robot_arm/4 and
% robot_camera/3 (kb/grasps.pl) are gathered here and passed down as lists;
% without robot_arm/4 or robot_camera/3 clauses for a robot, the PR2's arms
% and head are used. Loaded after world.pl, as library predicates.

%% '$reach_arms'(+Robot, -Arms)
% Arms is [arm(Name, BaseLink, ToolFrame), ...] for Robot (a model name).
'$reach_arms'(R, Arms) :-
    (   current_predicate(robot_arm/4),
        findall(arm(A, B, T), robot_arm(R, A, B, T), L),
        L \== []
    ->  Arms = L
    ;   Arms = [arm(left, torso_lift_link, l_gripper_tool_frame),
                arm(right, torso_lift_link, r_gripper_tool_frame)]
    ).

%% '$reach_camera'(+Robot, -Camera)
% Camera is camera(BaseLink, OpticalFrame), the head chain of Robot.
'$reach_camera'(R, Cam) :-
    (   nonvar(R),
        current_predicate(robot_camera/3),
        robot_camera(R, B, C)
    ->  Cam = camera(B, C)
    ;   Cam = camera(torso_lift_link, wide_stereo_optical_frame)
    ).

%% '$reach_grasps'(+Type, -Grasps)
% Grasps is [g(Name, GraspPose, PreGraspOffset), ...] for objects of Type.
'$reach_grasps'(T, Gs) :-
    (   current_predicate(grasp/4)
    ->  findall(g(N, P, Off), grasp(T, N, P, Off), Gs)
    ;   Gs = []
    ).

%% '$reach_grasps'(+Type, -Grasps, +Obj, +Pred)
% As '$reach_grasps'/2; when the caller named Obj and its Type has no
% grasps, a warning (once per type in an engine) says why nothing will be
% reachable: a scene that does not load kb/grasps.pl would otherwise see
% reachable/2 fail without a word.
'$reach_grasps'(T, Gs, O, Pred) :-
    '$reach_grasps'(T, Gs),
    (   Gs == [],
        nonvar(O)
    ->  '$reach_no_grasps'(T, Pred)
    ;   true
    ).

'$reach_no_grasps'(T, Pred) :-
    (   nb_current('$reach_no_grasps', L)
    ->  true
    ;   L = []
    ),
    (   memberchk(T, L)
    ->  true
    ;   nb_setval('$reach_no_grasps', [T|L]),
        print_message(warning,
                      format("~w: no grasp/4 for objects of type ~q, so none is reachable (kb/grasps.pl declares grasps by type)",
                             [Pred, T]))
    ).

'$reachable'(W, R, O, Pred) :-
    copy_term(O, O0),
    '$reach_objects'(W, R, O, Os, Pred),
    '$reach_arms'(R, Arms),
    '$world_member'(O-T, Os),
    '$reach_grasps'(T, Gs, O0, Pred),
    '$reachable'(W, R, O, Arms, Gs, true, [_|_], Pred).

'$reachable_arm'(W, R, O, A, Pred) :-
    copy_term(O, O0),
    '$reach_objects'(W, R, O, Os, Pred),
    '$reach_arms'(R, Arms0),
    findall(arm(A, B, T), '$world_member'(arm(A, B, T), Arms0), Arms),
    '$world_member'(O-Ty, Os),
    '$reach_grasps'(Ty, Gs, O0, Pred),
    '$reachable'(W, R, O, Arms, Gs, false, As, Pred),
    '$world_member'(A, As).

%% reachable(?W, +Robot, ?Obj)
% Some grasp of Obj's type (grasp/4) has an inverse-kinematics solution
% for one of Robot's arms from where Robot stands, the gripper within 1 cm
% and 0.1 rad of the grasp pose. Enumerates objects when Obj is unbound.
reachable(W, R, O) :- '$reachable'(W, R, O, reachable/3).

%% reachable(+Robot, ?Obj)
% reachable/3 in the current world.
reachable(R, O) :- '$reachable'(_, R, O, reachable/2).

%% reachable_arm(?W, +Robot, ?Obj, ?Arm)
% As reachable/3, naming the arm; enumerates the arms that reach.
reachable_arm(W, R, O, A) :- '$reachable_arm'(W, R, O, A, reachable_arm/4).

%% reachable_arm(+Robot, ?Obj, ?Arm)
% reachable_arm/4 in the current world.
reachable_arm(R, O, A) :- '$reachable_arm'(_, R, O, A, reachable_arm/3).

'$blocking'(W, R, O, Bs, Pred) :-
    copy_term(O, O0),
    '$reach_objects'(W, R, O, Os, Pred),
    '$reach_arms'(R, Arms),
    '$world_member'(O-T, Os),
    '$reach_grasps'(T, Gs, O0, Pred),
    '$blocking'(W, R, O, Arms, Gs, L, Pred),
    sort(L, Bs).

%% blocking(?W, +Robot, ?Obj, -Blockers)
% Blockers is the sorted list of objects and links that Robot's links
% collide with in its reaching configurations for Obj (each arm and grasp
% with an IK solution: the grasp and the pre-grasp), leaving out Obj and
% what Obj stands on. Fails when Obj is not reachable.
blocking(W, R, O, Bs) :- '$blocking'(W, R, O, Bs, blocking/4).

%% blocking(+Robot, ?Obj, -Blockers)
% blocking/4 in the current world.
blocking(R, O, Bs) :- '$blocking'(_, R, O, Bs, blocking/3).

%% look_at(+Robot, +Target)
% Pan and tilt Robot's head so that its camera's optical axis passes
% through Target (a pose, or an object: the centre of its box). Undone on
% backtracking, as assert_joint_state/3; fails where the joint limits
% forbid it.
look_at(R, T) :-
    '$reach_camera'(R, Cam),
    '$look_at'(R, T, Cam, look_at/2).

'$reach_sampled'(R, O, T, Pred) :-
    (   var(O)
    ->  throw(error(instantiation_error, Pred))
    ;   true
    ),
    '$reach_objects'(_, R, O, [O-T], Pred).

%% poses_for_reaching(+Robot, +Obj, -BasePose)
% BasePose is a pose for Robot's base, sampled around Obj (0.2 to 0.7 m
% beyond the front of the base, facing it), from which the base is free
% and Obj is reachable. Lazy and seeded (set_random/1); gives up after
% max_location_samples candidates or 30 rejections in a row.
poses_for_reaching(R, O, P) :-
    '$reach_sampled'(R, O, T, poses_for_reaching/3),
    '$reach_arms'(R, Arms),
    '$reach_grasps'(T, Gs, O, poses_for_reaching/3),
    '$poses_for_reaching'(R, O, Arms, Gs, P).

%% poses_for_seeing(+Robot, +Obj, -BasePose)
% As poses_for_reaching/3, 0.3 to 1.5 m beyond the base front, each
% validated by pointing the head at Obj (look_at/2) and visible/3 from
% there.
poses_for_seeing(R, O, P) :-
    '$reach_sampled'(R, O, _, poses_for_seeing/3),
    '$reach_camera'(R, Cam),
    '$poses_for_seeing'(R, O, Cam, P).
