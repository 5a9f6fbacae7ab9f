-- A runtime error after a motion: file:line, a traceback, a controlled stop.
-- expect-status: failed
-- expect-reason: attempt to index a nil value (local 'target')
-- expect-line: 11
-- expect-stop: stop
-- expect-motions: 1
-- expect-traceback: in local 'aim'
eel.forward{distance = 1}
local function aim()
  local target = nil
  return target.x
end
aim()
