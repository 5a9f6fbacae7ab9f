-- Unbounded recursion: a stack overflow error, not a crash.
-- budget-memory: 268435456
-- expect-status: failed
-- expect-reason: stack overflow
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
local function dive(n)
  return 1 + dive(n + 1)
end
dive(1)
