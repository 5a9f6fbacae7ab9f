-- A backtracking pattern that would run for centuries in C, where no hook can reach it: the
-- sandbox bounds its worst case before matching and refuses it.
-- expect-status: failed
-- expect-reason: over the sandbox's limit
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
local found = string.rep("a", 40000):find(".-.-.-.-.-.-b")
eel.forward{distance = 1}
