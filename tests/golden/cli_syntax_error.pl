% A syntax error is reported with its file, line and column; loading goes
% on with the next clause.
p(1).
p(2) :- .
p(3).
q(X :- X.
q(4).
