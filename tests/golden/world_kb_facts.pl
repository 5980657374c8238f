% The world library reads the KB's facts one way (builtins/src/kb.rs): the
% clauses a call would see now. A retracted alias is gone at once, also from
% a predicate long enough (over 32 clauses) that a retract from its middle
% leaves the clause in place, stamped dead, until the list is compacted.
:- dynamic alias/2.
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.05], [0, 0, 0, 1])).
:- forall(between(1, 40, I), (atom_concat(a, I, A), assertz(alias(A, cup)))).
% A rule is not a fact: the world library does not run it.
alias(by_rule, X) :- X = cup.
