-- Degrees as a string.
-- expect-status: failed
-- expect-reason: eel.turn: angle="90" must be a number
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.turn{angle = "90"}
