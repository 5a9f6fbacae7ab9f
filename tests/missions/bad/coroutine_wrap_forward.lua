-- coroutine.wrap of eel.forward: the motion would yield to the mission, not to the engine.
-- expect-status: failed
-- expect-reason: motions run in the mission body only
-- expect-line: 8
-- expect-stop: stop
-- expect-motions: 0
local sneaky = coroutine.wrap(eel.forward)
sneaky{distance = 1}
