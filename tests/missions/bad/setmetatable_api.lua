-- Swapping the API table's metatable.
-- expect-status: failed
-- expect-reason: cannot change a protected metatable
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
setmetatable(eel, {__index = {forward = function() end}})
