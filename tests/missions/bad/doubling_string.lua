-- A string doubled until it bursts the cap.
-- expect-status: failed
-- expect-reason: memory budget exceeded
-- expect-line: 8
-- expect-stop: stop
-- expect-motions: 0
local s = "eel"
while true do s = s .. s end
