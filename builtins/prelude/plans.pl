% Plans (predicates.md section 5; the ICRA 2013 paper, section V.A):
% achieve/1, perceive/1 and at_location/2, written over perform/1 and
% resolve/2. Each runs inside with_task/2, which records the task tree
% (goal, parent, start, end, status, error): a failure or an error inside
% a plan is recorded there, then passed on, so flaws can be matched on
% the task tree afterwards. Loaded after process_modules.pl, as library
% predicates.

%% achieve(+Occasion)
% Make Occasion true, as a task whose goal is achieve(Occasion):
%   - object_in_hand(O): go where O can be reached
%     (a(location, [to(reach), obj(O)])), perceive it, grasp it and lift
%     it; nothing to do when an arm of the robot holds O already;
%   - object_placed_at(O, L): with O in hand (achieved first if needed),
%     resolve L (a pose or a location designator) to a pose, go where the
%     robot can reach O at that pose (a(location, [to(reach), obj(O),
%     location(Pose)])), look at the pose and put O down there;
%   - loc(O, L): object_in_hand(O), then object_placed_at(O, L).
% Another occasion is domain_error(occasion, G); an unbound one an
% instantiation error (both naming achieve/1).
achieve(G) :-
    (   var(G)
    ->  throw(error(instantiation_error, achieve/1))
    ;   '$plan_occasion'(G)
    ->  with_task(achieve(G), '$plan_achieve'(G))
    ;   throw(error(domain_error(occasion, G), achieve/1))
    ).

'$plan_occasion'(object_in_hand(O)) :- '$plan_object'(O, achieve/1).
'$plan_occasion'(object_placed_at(O, L)) :-
    '$plan_object'(O, achieve/1),
    '$plan_location_arg'(L, achieve/1).
'$plan_occasion'(loc(O, L)) :-
    '$plan_object'(O, achieve/1),
    '$plan_location_arg'(L, achieve/1).

'$plan_object'(O, P) :-
    (   var(O)
    ->  throw(error(instantiation_error, P))
    ;   atom(O)
    ->  true
    ;   throw(error(type_error(object, O), P))
    ).

'$plan_location_arg'(L, P) :-
    (   var(L)
    ->  throw(error(instantiation_error, P))
    ;   true
    ).

'$plan_achieve'(object_in_hand(O)) :-
    (   '$plan_in_hand'(O)
    ->  true
    ;   at_location(a(location, [to(reach), obj(O)]),
                    ( perceive(O),
                      perform(an(action, [to(grasp), obj(O)])),
                      perform(an(action, [to(lift), obj(O)])) ))
    ).
'$plan_achieve'(object_placed_at(O, L)) :-
    (   '$plan_in_hand'(O)
    ->  true
    ;   achieve(object_in_hand(O))
    ),
    '$plan_pose'(L, P),
    at_location(a(location, [to(reach), obj(O), location(P)]),
                ( perform(an(action, [to(look_at), at(P)])),
                  perform(an(action, [to(put_down), obj(O), at(P)])) )).
'$plan_achieve'(loc(O, L)) :-
    achieve(object_in_hand(O)),
    achieve(object_placed_at(O, L)).

% Does an arm of the default robot hold O?
'$plan_in_hand'(O) :-
    '$pm_default_robot'(R),
    '$reach_arms'(R, Arms),
    '$pm_held'(R, O, Arms, _, achieve/1).

'$plan_pose'(L, P) :-
    (   L = pose(_, _)
    ->  P = L
    ;   resolve(L, P)
    ).

%% perceive(+Object)
% Point the head at Object and perceive it (the perception process
% module: it succeeds only when Object is visible from the camera then),
% as a task whose goal is perceive(Object).
perceive(O) :-
    '$plan_object'(O, perceive/1),
    with_task(perceive(O),
              ( perform(an(action, [to(look_at), obj(O)])),
                perform(an(action, [to(perceive), obj(O)])) )).

%% at_location(+Location, :Goal)
% Drive to Location (a pose, or a location designator, resolved: on
% backtracking the next solution) and run Goal there, as a task whose
% goal is at_location(Location).
at_location(L, G) :-
    '$plan_location_arg'(L, at_location/2),
    (   var(G)
    ->  throw(error(instantiation_error, at_location/2))
    ;   callable(G)
    ->  true
    ;   throw(error(type_error(callable, G), at_location/2))
    ),
    with_task(at_location(L),
              ( '$plan_pose'(L, P),
                perform(an(action, [type(navigation), goal(P)])),
                call(G) )).
