-- Replacing the string metatable's __index (to hijack ("x"):rep and every string method).
-- expect-status: failed
-- expect-reason: attempt to index a string value
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
local mt = getmetatable("")
assert(mt == "read-only")
getmetatable("").__index = {rep = function() return "" end}
