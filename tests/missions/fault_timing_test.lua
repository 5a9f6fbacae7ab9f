-- Faults strike at the mission time they are scheduled for, to the control cycle, whatever
-- the host's speed: sim.fault{at = S} is applied by the control cycle at S (the executor's
-- schedule, not the engine's wall-time slices), on the stepped clock (`anguilla test`) and in
-- real time (`anguilla test --realtime`). Every motion's result carries the injection time and,
-- when the fault ended it, the detection time (injected_at, detected_at; mission time [s]).
--
-- Bounds (REEL II's robot file, 200 Hz): a fault or EMCY arrives with the next cycle's frames;
-- a drive off the bus is silent for control.feedback_timeout_s = 0.05 s; a lost heartbeat is
-- noticed can.heartbeat_timeout_s = 0.15 s after the last one (sent every 0.05 s); a stuck
-- joint when its following error passes 0.3 rad, which takes the gait up to a second or two.
-- In real time a cycle may run late on a loaded host: there the injection may come up to
-- LATE seconds after its time (the parameter `late`, 0 on the stepped clock).
-- `-p thorough=false` keeps the one-case-per-kind set (the real-time run: each case costs
-- its mission time in wall time).
local LATE = mission.param("late", 0.0, {min = 0, max = 1})  -- [s]
local thorough = mission.param("thorough", true)
local CYCLE = 0.005
local detection = {
  fault = 2 * CYCLE,
  emcy = 2 * CYCLE,
  ["bus-off"] = 0.05 + 3 * CYCLE,
  ["drop-heartbeat"] = 0.15 + 0.05 + 3 * CYCLE,
  stuck = 3.0,
}
local stopping = {"fault", "emcy", "bus-off", "drop-heartbeat", "stuck"}

local function struck(r, kind, at, what)
  expect.that(not r.ok, what .. ": the motion failed (" .. tostring(r.reason) .. ")")
  expect.that(r.injected_at ~= nil, what .. ": the result carries injected_at")
  expect.that(r.injected_at >= at - 1e-9 and r.injected_at < at + CYCLE + LATE,
              what .. ": injected at " .. r.injected_at .. " s, scheduled for " .. at .. " s")
  expect.that(r.detected_at ~= nil, what .. ": the result carries detected_at")
  local delay = r.detected_at - r.injected_at
  expect.that(delay >= 0 and delay <= detection[kind] + LATE,
              what .. ": detected " .. delay .. " s after the injection (bound " ..
              detection[kind] .. " s)")
  expect.that(r.reason:find("fault") ~= nil, what .. ": the reason says fault: " .. r.reason)
end

-- The issue's own case: joint 2 faults at 1 s, during the first period of a 2 m forward step.
for _, kind in ipairs(stopping) do
  test(kind .. " at 1.0 s fails a forward step in its first period", function()
    sim.fault{kind = kind, joint = 2, at = 1.0}
    local r = eel.forward{distance = 2.0, on_fail = "return"}
    struck(r, kind, 1.0, kind)
    expect.that(r.periods == 1, kind .. ": failed in its first period (" .. r.periods .. " played)")
  end)
end

-- Several times within each motion (after its start: the first periods, a later one), one
-- run each (a stopped run stays stopped until an operator's recovery), for the kinds whose
-- detection does not depend on how the gait moves the joint.
local motions = {
  {"forward", function() return eel.forward{distance = 3.0, on_fail = "return"} end},
  {"turn", function() return eel.turn{angle = math.rad(120), on_fail = "return"} end},
  {"parallel", function() return eel.parallel{distance = 1.0, on_fail = "return"} end},
  {"hold", function() return eel.hold{seconds = 12, on_fail = "return"} end},
  {"go_to", function() return eel.go_to{x = -2.0, y = 1.5, on_fail = "return"} end},
}
if thorough then
  for _, m in ipairs(motions) do
    for _, kind in ipairs{"fault", "bus-off", "drop-heartbeat"} do
      for joint, offset in ipairs{0.4, 2.35, 7.1} do
        test(string.format("%s on joint %d at +%.2f s during %s", kind, joint, offset, m[1]),
             function()
          local at = eel.state().t + offset
          sim.fault{kind = kind, joint = joint, at = at}
          struck(m[2](), kind, at, string.format("%s %s at +%.2f s", m[1], kind, offset))
        end)
      end
    end
  end
else
  for _, m in ipairs(motions) do
    test("fault at +2.35 s during " .. m[1], function()
      local at = eel.state().t + 2.35
      sim.fault{kind = "fault", joint = 3, at = at}
      struck(m[2](), "fault", at, m[1] .. " +2.35")
    end)
  end
end

test("a stuck joint is not seen while the joints are held, and stops the next motion", function()
  sim.fault{kind = "stuck", joint = 2, at = 1.0}
  local held = eel.hold{seconds = 3, on_fail = "return"}
  expect.that(held.ok, "the hold ends well: a held joint builds no following error")
  expect.near(held.injected_at, 1.0, CYCLE + LATE, "the hold's result shows the injection")
  expect.that(held.detected_at == nil, "and no detection")
  local r = eel.forward{distance = 2.0, on_fail = "return"}
  expect.that(not r.ok, "the forward step finds the stuck joint")
  expect.that(r.injected_at == nil, "its own span had no injection")
  expect.that(r.detected_at ~= nil and r.detected_at > 3.0, "detected once it moved the joint")
end)

for _, kind in ipairs{"refuse-sdo", "corrupt"} do
  test(kind .. " at 1.0 s does not stop a forward step", function()
    sim.fault{kind = kind, joint = 2, at = 1.0}
    local r = eel.forward{distance = 1.0, on_fail = "return"}
    expect.that(r.ok, kind .. ": the step succeeded (" .. tostring(r.reason) .. ")")
    expect.that(r.injected_at ~= nil and r.injected_at >= 1.0 - 1e-9 and
                r.injected_at < 1.0 + CYCLE + LATE,
                kind .. ": injected at its time: " .. tostring(r.injected_at))
    expect.that(r.detected_at == nil, kind .. ": nothing detected")
  end)
end

test("a fault scheduled after the motion does not touch it", function()
  sim.fault{kind = "fault", joint = 1, at = 1000}
  local r = eel.forward{distance = 1.0, on_fail = "return"}
  expect.that(r.ok, "the step succeeded")
  expect.that(r.injected_at == nil and r.detected_at == nil, "and saw no fault")
end)

test("after a fault the next motion fails with its reason, and on_fail = return gets it", function()
  sim.fault{kind = "fault", joint = 2, at = 1.0}
  local first = eel.forward{distance = 1.0, on_fail = "return"}
  expect.that(not first.ok, "the struck step failed")
  local next = eel.hold{seconds = 1, on_fail = "return"}
  expect.that(not next.ok, "the next motion is not run")
  expect.that(next.reason:find("not run: the executor is stopped after a fault") ~= nil,
              "and says why: " .. next.reason)
  local ok, err = pcall(eel.forward, {distance = 1.0})
  expect.that(not ok and tostring(err):find("not run") ~= nil,
              "with on_fail = error it raises the same reason: " .. tostring(err))
end)
