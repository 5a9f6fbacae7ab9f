-- Lua that never yields: the instruction budget ends it; pcall cannot hold it back.
-- expect-status: failed
-- expect-reason: instruction budget exceeded
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
while true do
  pcall(function() while true do end end)
end
