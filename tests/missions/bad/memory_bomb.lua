-- A table that grows without bound: the memory cap ends it, even through pcall.
-- expect-status: failed
-- expect-reason: memory budget exceeded
-- expect-line: 10
-- expect-stop: stop
-- expect-motions: 1
eel.forward{distance = 1}
local hoard = {}
pcall(function()
  while true do hoard[#hoard + 1] = {1, 2, 3, 4} end
end)
eel.forward{distance = 1}
