-- error() with a table: the message says so, the line comes from the stack.
-- expect-status: failed
-- expect-reason: (error object is a table value)
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
error({code = 42})
