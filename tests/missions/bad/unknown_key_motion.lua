-- A misspelt argument is an error, never ignored.
-- expect-status: failed
-- expect-reason: eel.forward: unknown argument 'distnace'
-- expect-line: 7
-- expect-stop: stop
-- expect-motions: 0
eel.forward{distnace = 1}
