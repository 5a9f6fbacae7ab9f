-- Deleting a file: no os.remove either.
-- expect-status: failed
-- expect-reason: attempt to call a nil value (field 'remove')
-- expect-line: 9
-- expect-stop: stop
-- expect-motions: 0
-- expect-kept: keep_me.txt
local dir = mission.param("dir", "/tmp")
os.remove(dir .. "/keep_me.txt")
