-- The debug library (which could reach any upvalue or metatable) is absent.
-- expect-status: failed
-- expect-reason: attempt to index a nil value (global 'debug')
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
local info = debug.getinfo(1)
