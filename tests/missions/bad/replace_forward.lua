-- Plain assignment over an API function.
-- expect-status: failed
-- expect-reason: eel.forward is read-only
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.forward = function() end
