-- A million gait periods.
-- expect-status: failed
-- expect-reason: periods=1000000 is out of range
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.forward{distance = 1, periods = 1e6}
