-- string.dump (bytecode out) is gone.
-- expect-status: failed
-- expect-reason: attempt to call a nil value (field 'dump')
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
local code = string.dump(function() return 1 end)
