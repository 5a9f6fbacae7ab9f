-- Stopping the garbage collector (to grow past the cap faster).
-- expect-status: failed
-- expect-reason: collectgarbage("stop") is not available in missions
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
collectgarbage("stop")
