-- A mission that does not parse: nothing runs, the robot is stopped all the same.
-- expect-status: failed
-- expect-reason: syntax error: 'end' expected (to close 'for' at line 7) near <eof>
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
for i = 1, 3 do
  eel.forward{distance = 1}
