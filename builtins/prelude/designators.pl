% Location designators (predicates.md section 4; the ICRA 2013 paper,
% sections III and IV): resolve/2 over the samplers poses_on/3,
% poses_for_reaching/3 and poses_for_seeing/3. A designator is compiled, as
% the paper compiles (a location (for cup) (on counter) (reachable-for
% robot)), into a generator of candidates and a test of each candidate
% with tentative world changes (assert_pose/2 under \+ \+, undone before
% the next candidate). Solutions come lazily, on backtracking, in sampled
% order (the engine's one generator, set_random/1). Every solution given is
% recorded on the running timeline, and the solutions a best_projection/3
% kept for the same designator (a variant) are tried first. Loaded after
% reaching.pl, as library predicates.

%% resolve(+Designator, -Solution)
% Solution satisfies every property of the location designator
% a(location, Props), lazily and in sampled order. Two kinds:
%   - where an object goes: on(Support) with for(Obj) (or obj(Obj)),
%     optionally reachable_for(Robot) and visible_for(Robot): Solution is a
%     pose of Obj resting on Support (poses_on/3), free of collisions, from
%     which (with Obj tentatively put there) some base pose lets Robot reach
%     it (poses_for_reaching/3), or see it (poses_for_seeing/3);
%   - where the robot stands: to(reach) and/or to(see) with obj(Obj) (or
%     for(Obj)), optionally reachable_for(Robot) or visible_for(Robot) to
%     name the robot (default: the robot of the KB's robot_arm/4, else
%     pr2) and location(L) (a pose, or a location designator: its first
%     solution) to stand for Obj as it will be at L (a put-down): Solution
%     is a base pose.
% Gives up after max_location_samples candidates or 30 rejections in a
% row. Errors (naming resolve/2): an unbound designator or property
% list is an instantiation error; a term that is no designator
% type_error(designator, D); a designator of another kind (an(action, _),
% an(object, _)) domain_error(location_designator, D); an unknown property
% domain_error(location_property, P); properties that describe neither
% kind (on/1 without for/1, to/1 without obj/1, to(fly))
% domain_error(location_designator, D).
resolve(D, S) :-
    '$desig_kind'(D, K),
    '$designator_preferred'(D, Pref),
    (   '$world_member'(S0, Pref),
        '$desig_valid'(K, S0, all)
    ;   '$desig_sample'(K, S0)
    ),
    '$designator_record'(D, S0),
    S = S0.

%% '$desig_kind'(+Designator, -Kind)
% Kind is place(Obj, Support, Checks) or stand(Robot, Obj, Purposes,
% Where); the errors of resolve/2.
'$desig_kind'(D, _) :-
    var(D),
    !,
    throw(error(instantiation_error, resolve/2)).
'$desig_kind'(D, K) :-
    (   D = a(location, Ps)
    ->  true
    ;   D = a(_, _)
    ->  throw(error(domain_error(location_designator, D), resolve/2))
    ;   D = an(_, _)
    ->  throw(error(domain_error(location_designator, D), resolve/2))
    ;   throw(error(type_error(designator, D), resolve/2))
    ),
    '$desig_props'(Ps, D),
    (   '$desig_kind_'(Ps, K0)
    ->  '$desig_where'(K0, K)
    ;   throw(error(domain_error(location_designator, D), resolve/2))
    ).

% A location(L) given as a designator is resolved once, first: the robot
% stands for the object as it will be at L's first solution (enumerating
% the pairs of both would be a product, and not what a plan asks).
'$desig_where'(stand(R, O, Ps, at(L)), K) :-
    !,
    once('$desig_pose'(L, P)),
    K = stand(R, O, Ps, at(P)).
'$desig_where'(K, K).

'$desig_props'(Ps, _) :-
    var(Ps),
    !,
    throw(error(instantiation_error, resolve/2)).
'$desig_props'(Ps, _) :-
    \+ is_list(Ps),
    !,
    throw(error(type_error(list, Ps), resolve/2)).
'$desig_props'(Ps, _) :-
    '$world_member'(P, Ps),
    \+ '$desig_property'(P),
    !,
    (   var(P)
    ->  throw(error(instantiation_error, resolve/2))
    ;   throw(error(domain_error(location_property, P), resolve/2))
    ).
'$desig_props'(_, _).

'$desig_property'(P) :- var(P), !, fail.
'$desig_property'(on(S)) :- nonvar(S).
'$desig_property'(for(O)) :- atom(O).
'$desig_property'(obj(O)) :- atom(O).
'$desig_property'(reachable_for(R)) :- atom(R).
'$desig_property'(visible_for(R)) :- atom(R).
'$desig_property'(to(reach)).
'$desig_property'(to(see)).
'$desig_property'(location(L)) :- nonvar(L).

'$desig_object'(Ps, O) :-
    (   memberchk(for(O), Ps)
    ->  true
    ;   memberchk(obj(O), Ps)
    ).

'$desig_kind_'(Ps, place(O, S, Checks)) :-
    memberchk(on(S), Ps),
    '$desig_object'(Ps, O),
    \+ memberchk(to(_), Ps),
    \+ memberchk(location(_), Ps),
    findall(C, ( '$world_member'(P, Ps), '$desig_check'(P, C) ), Checks).
'$desig_kind_'(Ps, stand(R, O, Purposes, Where)) :-
    \+ memberchk(on(_), Ps),
    '$desig_object'(Ps, O),
    findall(P, '$world_member'(to(P), Ps), Purposes0),
    Purposes0 \== [],
    sort(Purposes0, Purposes),
    (   memberchk(reachable_for(R), Ps)
    ->  true
    ;   memberchk(visible_for(R), Ps)
    ->  true
    ;   '$pm_default_robot'(R)
    ),
    (   memberchk(location(L), Ps)
    ->  Where = at(L)
    ;   Where = here
    ).

'$desig_check'(reachable_for(R), reach(R)).
'$desig_check'(visible_for(R), see(R)).

%% '$desig_sample'(+Kind, -Solution)
% The sampled candidates that pass the designator's tests, until the
% sampler gives up (max_location_samples candidates) or 30 candidates in
% a row are rejected here.
'$desig_sample'(K, S) :-
    C = misses(0),
    '$desig_candidate'(K, S),
    (   '$desig_valid'(K, S, rest)
    ->  nb_setarg(1, C, 0)
    ;   arg(1, C, M0),
        M is M0 + 1,
        nb_setarg(1, C, M),
        M >= 30,
        !,
        fail
    ).

%% '$desig_candidate'(+Kind, -Solution)
% The generator: a pose on the support, or a base pose from the sampler
% of the first purpose (reach before see), which validates it for that
% purpose already.
'$desig_candidate'(place(O, S, _), P) :-
    poses_on(S, O, P).
'$desig_candidate'(stand(R, O, [P1|_], here), B) :-
    '$desig_stand_sampler'(P1, R, O, B).
'$desig_candidate'(stand(R, O, Ps, at(Pose)), B) :-
    current_world(W0),
    world_copy(W0, W1),
    with_world(W1, ( '$desig_put'(O, Pose),
                     '$desig_candidate'(stand(R, O, Ps, here), B) )).

'$desig_stand_sampler'(reach, R, O, B) :- poses_for_reaching(R, O, B).
'$desig_stand_sampler'(see, R, O, B) :- poses_for_seeing(R, O, B).

%% '$desig_pose'(+Location, -Pose)
% A location given as a pose, or as a location designator (resolved).
'$desig_pose'(L, P) :-
    (   L = pose(_, _)
    ->  P = L
    ;   resolve(L, P)
    ).

% Put O at P tentatively: released from a gripper first (an attached
% object follows its link).
'$desig_put'(O, P) :-
    detach(O),
    assert_pose(O, P).

%% '$desig_valid'(+Kind, +Solution, +Which)
% The tests of a candidate, with tentative world changes that are undone
% before it returns (\+ \+). Which is `rest` for a sampled candidate (its
% sampler has checked the first purpose already) or `all` for a kept
% solution of an earlier projection.
'$desig_valid'(place(O, S, Checks), P, Which) :-
    \+ \+ ( (   Which == all
            ->  '$desig_put'(O, P),
                supported_by(O, S0),
                '$desig_same_support'(S, S0)
            ;   '$desig_put'(O, P)
            ),
            '$desig_checks'(Checks, O) ).
'$desig_valid'(stand(R, O, Ps, Where), B, Which) :-
    (   Which == all
    ->  Tests = Ps
    ;   Ps = [_|Tests]
    ),
    \+ \+ ( (   Where = at(Pose)
            ->  '$desig_put'(O, Pose)
            ;   true
            ),
            assert_pose(R, B),
            '$desig_stand_checks'(Tests, R, O) ).

% A kept solution on the same support: the support as written (an alias)
% or the reference supported_by/2 gives.
'$desig_same_support'(S, S) :- !.
'$desig_same_support'(S, S0) :-
    current_predicate(alias/2),
    alias(S, S0),
    !.

'$desig_checks'([], _).
'$desig_checks'([C|Cs], O) :-
    '$desig_check_'(C, O),
    '$desig_checks'(Cs, O).

'$desig_check_'(reach(R), O) :- once(poses_for_reaching(R, O, _)).
'$desig_check_'(see(R), O) :- once(poses_for_seeing(R, O, _)).

'$desig_stand_checks'([], _, _).
'$desig_stand_checks'([T|Ts], R, O) :-
    '$desig_stand_check'(T, R, O),
    '$desig_stand_checks'(Ts, R, O).

'$desig_stand_check'(reach, R, O) :- reachable(R, O).
'$desig_stand_check'(see, R, O) :- look_at(R, O), visible(R, O).
