-- A runaway loop inside a coroutine of the mission's own: coroutines inherit the budget hook.
-- expect-status: failed
-- expect-reason: instruction budget exceeded
-- expect-line: 8
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
local spin = coroutine.wrap(function() while true do end end)
spin()
