-- Few Lua instructions but quadratic work in C (inserting at the front of a growing table):
-- the wall-clock budget between two motions catches it at the next hook.
-- budget-instructions: 1000000000000
-- budget-wall: 0.5
-- expect-status: failed
-- expect-reason: wall-clock budget exceeded
-- expect-line: 12
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
local t = {}
for i = 1, 1e7 do table.insert(t, 1, i) end
