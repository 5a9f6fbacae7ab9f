-- Reaching the real eel table through its metatable: the metatable is protected.
-- expect-status: failed
-- expect-reason: attempt to index a nil value (field '__index')
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
local mt = getmetatable(eel)
assert(mt == "read-only")
mt.__index.forward = function() end
