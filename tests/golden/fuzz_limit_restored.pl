% Found by the run_program fuzz target: main/0 builds a long list, and its
% type error carries the list twice, so the heap grows past 16 MiB and the
% next call polls. That call was the handler of call_with_inference_limit/3
% putting the outer limit back: the poll's resource error left the inner
% limit of 1,000 inferences in force after the catch, and count/1 then ran
% out of it. A call that puts a limit back no longer polls.
main :- length(X, 1114112), split_string(-(X, X), X, 0.5, X).
count(0) :- !.
count(N) :- N1 is N - 1, count(N1).
