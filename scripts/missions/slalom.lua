-- slalom.lua -- Tutorial 3: waypoints, handling failures, sideways steps.
--
-- Weaves through a line of gates along the x axis, passing them alternately on the left and
-- on the right, then side-steps onto the finish line.
--   anguilla run scripts/missions/slalom.lua -p gates=5 -p spacing=1.5 -p offset=0.5
--
-- eel.go_to{x=, y=, heading=} goes to a world-frame point; the runtime plans it as a turn, a
-- forward and an optional final turn. Here each leg is short enough for one forward step
-- (spacing <= 2.5 m and offset <= 0.8 m keep it under ~3 m).

local gates = mission.param("gates", 4, {min = 1, max = 12})
local spacing = mission.param("spacing", 1.5, {min = 0.5, max = 2.5})  -- metres between gates
local offset = mission.param("offset", 0.5, {min = 0.2, max = 0.8})    -- metres beside a gate
local retries = mission.param("retries", 1, {min = 0, max = 3})

mission.on_abort(function(reason) log.warn("slalom: " .. reason) end)

-- on_fail = "return" hands a failed step back instead of raising: the mission decides.
local function reach(x, y)
  for attempt = 0, retries do
    local r = eel.go_to{x = x, y = y, timeout = 120, on_fail = "return"}
    if r.ok then return r end
    log.warn(("slalom: go_to (%.2f, %.2f) failed (%s), attempt %d"):format(x, y, r.reason,
                                                                          attempt + 1))
  end
  error(("slalom: could not reach (%.2f, %.2f)"):format(x, y))
end

for gate = 1, gates do
  local side = (gate % 2 == 1) and offset or -offset  -- left of odd gates, right of even ones
  reach(gate * spacing, side)
  mission.checkpoint("gate " .. gate)
end

-- Face along the course again, swim past the last gate, then step sideways (eel.parallel
-- keeps the heading; positive is to the left) onto the centre line.
local last = (gates % 2 == 1) and offset or -offset
eel.go_to{x = (gates + 1) * spacing, y = last, heading = 0}
eel.parallel{distance = -last}
log.info("slalom: finished on the centre line")
