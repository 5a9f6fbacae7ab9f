-- A NaN distance (0/0): nothing moves.
-- expect-status: failed
-- expect-reason: eel.forward: distance=nan is not a finite number
-- expect-line: 8
-- expect-stop: stop
-- expect-motions: 0
local d = 0 / 0
eel.forward{distance = d}
