% The way a projection uses worlds, without the timeline code: a private
% copy of the world, then for each event a change and a snapshot (a copy,
% kept in a list as a timeline keeps its snapshots). BENCHMARKS.md measures
% the peak memory of N of these in a loop with /usr/bin/time -v:
%
%   envision kb/kitchen.pl builtins/benches/data/projection_loop.pl \
%       -g 'loop(10000)' -t halt
%
% Consult after kb/kitchen.pl (it needs the PR2 and the cup).

project_once(Snapshots) :-
    world_copy(_, W),
    with_world(W,
        ( assert_pose(pr2, pose([-0.6, 1.0, 0], [0, 0, 0.7071068, 0.7071068])),
          world_copy(_, S1),
          assert_joint_state(pr2, torso_lift_joint, 0.2),
          world_copy(_, S2),
          attach(cup, pr2, r_gripper_tool_frame),
          world_copy(_, S3),
          assert_pose(pr2, pose([0.6, -0.2, 0], [0, 0, 0, 1])),
          world_copy(_, S4),
          detach(cup),
          world_copy(_, S5)
        )),
    Snapshots = [S1, S2, S3, S4, S5].

% N projections, failure-driven (each one's worlds are reclaimed).
loop(N) :-
    (   between(1, N, _), project_once(S), length(S, 5), fail
    ;   true
    ).

% N projections, 20 at a time collected by findall/3 (as a search for the
% best of 20 would), the batch dropped on backtracking.
batches(N) :-
    B is N // 20,
    (   between(1, B, _),
        findall(S, (between(1, 20, _), project_once(S)), L),
        length(L, 20), fail
    ;   true
    ).
