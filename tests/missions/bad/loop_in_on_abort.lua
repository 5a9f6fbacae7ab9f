-- An on_abort handler that never returns: its own budget ends it and the robot gets a quick
-- stop instead of a controlled one.
-- expect-status: failed
-- expect-reason: boom
-- expect-line: 11
-- expect-stop: quick_stop
-- expect-motions: 1
-- expect-handler-error: instruction budget exceeded
mission.on_abort(function() while true do end end)
eel.forward{distance = 1}
error("boom")
