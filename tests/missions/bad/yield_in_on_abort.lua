-- An on_abort handler that yields: refused, the stop still happens.
-- expect-status: failed
-- expect-reason: cannot continue
-- expect-line: 10
-- expect-stop: stop
-- expect-motions: 0
-- expect-handler-error: an on_abort handler may not yield
mission.on_abort(function() coroutine.yield() end)
mission.on_abort(function() log.info("the next handler still runs") end)
error("cannot continue")
