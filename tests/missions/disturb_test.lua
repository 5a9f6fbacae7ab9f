-- Disturbances on the simulated eel (sim.disturb): a push and a water current move the body
-- (the truth shows it), and the closed loop still brings every step to its target: the
-- estimator sees the drift through the tracker's pose fixes and each period is re-planned
-- from the estimate. Bounds: a step within 0.5 m of its target (docs/design.md "Step tolerance").
local function dist(a, b) return math.sqrt((a.x - b.x)^2 + (a.y - b.y)^2) end

test("a push moves the resting eel and it glides to rest", function()
  local start = expect.truth()
  sim.disturb{push_y = 20.0}  -- 20 N s sideways: REEL II's 5 kg chain starts at 4 m/s
  eel.hold{seconds = 5}
  local after = expect.truth()
  expect.that(dist(after, start) > 0.3, "the push moved it: " .. dist(after, start) .. " m")
  local later = expect.truth()
  eel.hold{seconds = 2}
  local rest = expect.truth()
  expect.that(dist(rest, later) < 0.05, "and it came to rest: " .. dist(rest, later) .. " m in 2 s")
end)

test("a forward step reaches its target in a side current", function()
  local start = expect.truth()
  sim.disturb{current_y = 0.03}  -- 3 cm/s across the path: about 0.4 m over the step
  local r = eel.forward{distance = 3.0}
  expect.that(r.ok, "the step succeeded: " .. tostring(r.reason))
  expect.near(r.position_error, 0, 0.5, "step position error")
  local t = expect.truth()
  expect.that(dist(t, start) > 2.0, "it swam")
end)

test("the current carries a holding eel along, never faster than the water", function()
  local a = expect.truth()
  sim.disturb{current_x = 0.1, current_y = -0.05}
  eel.hold{seconds = 10}
  local b = expect.truth()
  -- Drag takes the body up to the water's speed from rest (quadratic drag: slowly at first),
  -- so the drift is along the current and at most v t (1.0 m, -0.5 m).
  expect.that(b.x - a.x > 0.2 and b.x - a.x <= 1.0, "x drift " .. (b.x - a.x) .. " m in (0.2, 1.0]")
  expect.that(b.y - a.y < -0.05 and b.y - a.y >= -0.5, "y drift " .. (b.y - a.y) .. " m in [-0.5, -0.05)")
end)

test("sim.disturb refuses nonsense", function()
  local ok, err = pcall(sim.disturb, {current_x = 0 / 0})
  expect.that(not ok, "NaN current refused")
  ok, err = pcall(sim.disturb, {push_x = 1e9})
  expect.that(not ok and tostring(err):find("push_x") ~= nil, "huge push refused: " .. tostring(err))
  ok, err = pcall(sim.disturb, {})
  expect.that(not ok, "an empty disturbance refused")
end)
