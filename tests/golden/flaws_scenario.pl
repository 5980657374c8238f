% The paper's scenario (kb/scenario.pl) and its behaviour flaws (kb/flaws.pl):
% a put-down location for the cup just in front of the plate gives the
% object_occluded and object_blocking flaws; a projection of the plan with
% the cup's location a designator, its flaws and cost; best_projection/3 of a
% few projections keeps the cheapest timeline's designator solutions, which
% resolve/2 then gives first. (The check over N = 20 projections is the
% integration test builtins/tests/scenario.rs.)
:- consult('../../kb/scenario.pl').
% The CPU ray caster, exact on every machine (predicates.md, rendering).
:- set_physics_flag(renderer, cpu).

%   names(+TL, -Names): the sorted names of TL's flaws, each once.
names(TL, Ns) :-
    flaws(TL, Fs),
    findall(N, member(flaw(N, _, _), Fs), Ns0),
    sort(Ns0, Ns).

%   critical(+TL): TL has an occluded or blocking object, or a failed task.
critical(TL) :-
    flaws(TL, Fs),
    member(flaw(N, _, _), Fs),
    memberchk(N, [object_occluded, object_blocking, task_failed]),
    !.

show(L) :- forall(member(X, L), (writeq(X), nl)).

r(X, R) :- R is round(X * 1000) / 1000.
