-- load with an environment of the mission's choosing.
-- expect-status: failed
-- expect-reason: the env argument is not available in missions
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
load("return 1", "chunk", "t", {})
