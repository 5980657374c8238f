% Found by the run_program fuzz target: terms that share their subterms
% grow by tens of megabytes a call when copied (each copy unrolls the
% sharing up to the copier's budget before it remembers), and a thousand
% calls went past any stack limit before the 4,096th call polled it: both
% took all the machine's memory. The heap's growth now makes the next call
% poll, so each is resource_error(memory) within a second.
%
% q/2 copies X<<X, whose two halves are the same term, and recurses on it.
q(W, Z) :- copy_term(<<(W, Z), X), q(X, X), last(Z, Z).
% p/1 catches length/2's type error about X/X, where X is the catcher's own
% variable: the ball is cyclic, and each level's ball holds the last one
% twice.
p(Y) :- catch(length(_, Y), X, true), p(/(X, X)), p(0).
