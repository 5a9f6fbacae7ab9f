-- The mission fails, and so does its on_abort handler: the handler's error is recorded, the
-- other handler still runs, the robot still gets a controlled stop.
-- expect-status: failed
-- expect-reason: lost the gate
-- expect-line: 12
-- expect-stop: stop
-- expect-motions: 1
-- expect-handler-error: on_abort broke too
mission.on_abort(function() error("on_abort broke too") end)
mission.on_abort(function(reason) log.warn("second handler ran: " .. reason) end)
eel.forward{distance = 1}
error("lost the gate")
