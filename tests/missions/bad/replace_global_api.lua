-- Replacing the whole eel table as a global.
-- expect-status: failed
-- expect-reason: cannot assign to global 'eel'
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel = {forward = function() end}
