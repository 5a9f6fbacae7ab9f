-- Loading precompiled bytecode (which could break the VM's invariants): text only.
-- expect-status: failed
-- expect-reason: attempt to load a binary chunk (mode is 't')
-- expect-line: 8
-- expect-stop: stop
-- expect-motions: 0
local bytecode = "\27LuaT\0\25\147\13\10\26\10\4\8\8\120\86\0\0\0\0\0\0\0\0\0\0\0\40\119\64\1"
local chunk = assert(load(bytecode))
