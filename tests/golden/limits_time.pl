% call_with_time_limit/2,3 (SWI-Prolog's library(time)): a goal that runs
% past its time is stopped by time_limit_exceeded (or
% time_limit_exceeded(Context)); a quick one runs as once/1; nested
% limits, the errors, sleep/1 cut short by the deadline.
loop :- loop.
quick(X) :- member(X, [a, b, c]).
stubborn :- repeat, catch(loop, _, true), fail.
% Powers of millions of bits take a tenth of a second each, in one call:
% the call after one polls the deadline, so the loop stops after its first
% power, not 4,096 calls later (found by the run_program fuzz target).
powers :- between(1, 1000, _), X is 9223372036854775807 ** 80000, X < 0.
% An expression that shares its subterms (X-X nested forty deep) is small
% but evaluates in 2^40 steps, in one call of is/2: the evaluation reads the
% deadline every million steps (found by the run_program fuzz target).
dag(X) :- (tab(min(X, 1000)) ; reverse(X, X)), dag(-(X, X)), dag(X).
% A term that shares its subterms writes text exponential in its size:
% each level prints twice the last (369 MB at the 25th level took one
% print/1 15 s). The writer reads the deadline as it goes (found by the
% run_program fuzz target).
doubling(X) :- with_output_to(string(_), print(X)), doubling([X, -2.5, X|0]).
% A failure-driven loop whose every round builds a big list: backtracking
% shrinks the heap, and the growth that makes a call poll is counted from
% there (it was counted from the last poll's mark, which the loop never
% passed again: 100 rounds ran 10 s; found by the run_program fuzz target).
rounds :- between(1, 100, _), length(X, 1114112), sort(0, @>=, X, _), fail.
% Two integers of a million bits each: their gcd took num-integer's binary
% gcd 5.5 s in one call, past any limit; the binary gcd, written out, reads
% the deadline every 1,024 steps (left open by the run_program fuzz target).
gcd_big(G) :- A is 3 ^ 700000 + 1, B is 7 ^ 380000 + 3, G is gcd(A, B).
% A failure-driven loop that writes a big integer each round: the writer
% asked its stop check every 4,096 steps, and an integer of a million bits
% is one step of 85 ms, so the loop ran to its end, 85 s past the limit
% (found by the run_program fuzz target). It asks right after such a step.
bigwrite :- between(1, 1000, _), X is 1 << 1000000, with_output_to(string(S), writeq(X)), S == "", fail.
% A recursion whose every call makes a power of 660,000 bits (15 ms): the
% bits that make the next call poll were counted per call, never passing
% the million of one, so the deadline was read every 4,096 calls: the 1,000
% calls here ran to their end, 15 s (found by the run_program fuzz target).
powrec(0) :- !.
powrec(N) :- _ is 97 ^ 100000, N1 is N - 1, powrec(N1).
% A failure-driven loop whose body builds a big list and fails: the heap
% grows only between a call and the backtracking that undoes it, where no
% call read its growth, so 300 rounds ran to their end, 2.1 s past the
% limit (found by the run_program fuzz target). Backtracking reads it too.
bigrounds :- between(1, 300, _), length(_, 1114112), fail.
