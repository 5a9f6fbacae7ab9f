-- Asking load for binary mode.
-- expect-status: failed
-- expect-reason: missions may load text chunks only
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
load("return 1", "chunk", "b")
