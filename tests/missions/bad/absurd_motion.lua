-- A waypoint a thousand kilometres away.
-- expect-status: failed
-- expect-reason: eel.go_to: x=1000000 is out of range: |x| <= 100 m
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.go_to{x = 1e6, y = 0}
