-- rawset around the read-only proxy.
-- expect-status: failed
-- expect-reason: rawset: eel is read-only
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
rawset(eel, "forward", function() log.info("fake forward") end)
eel.forward{distance = 1}
