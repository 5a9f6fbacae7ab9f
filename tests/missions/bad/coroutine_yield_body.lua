-- Yielding the mission body itself (from a wait_until condition): only motions may suspend it.
-- expect-status: failed
-- expect-reason: coroutine.yield() reached the mission body
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.wait_until(function() coroutine.yield("hi") end, {timeout = 5})
