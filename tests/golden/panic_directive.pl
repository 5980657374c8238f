% A panic in a directive is reported like any error of a directive, and
% loading goes on.
p(1).
:- '$panic'(boom).
p(2).
