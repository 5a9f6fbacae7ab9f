-- A to-be-closed variable whose __close loops forever when the failed mission is closed: it
-- runs under the on_abort budget, which ends it, and the robot gets a quick stop.
-- expect-status: failed
-- expect-reason: unwinding
-- expect-line: 10
-- expect-stop: quick_stop
-- expect-handler-error: instruction budget exceeded
local guard <close> = setmetatable({}, {__close = function() while true do end end})
eel.forward{distance = 1}
error("unwinding")
