-- An infinite angle (math.huge).
-- expect-status: failed
-- expect-reason: eel.turn: angle=inf is not a finite number
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.turn{angle = math.huge}
