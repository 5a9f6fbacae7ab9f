-- An on_abort handler that tries to swim home: refused (only eel.stop() is allowed there).
-- expect-status: failed
-- expect-reason: give up
-- expect-line: 10
-- expect-stop: stop
-- expect-motions: 1
-- expect-handler-error: eel.go_to is not allowed in on_abort
mission.on_abort(function() eel.go_to{x = 0, y = 0} end)
eel.forward{distance = 1}
error("give up")
