"""Python callbacks for C monitor functions.

``Monitor`` wraps a user function ``f(info)`` as a ctypes function pointer
of the given CFUNCTYPE.  A true return value asks the C run to stop (the
C side returns WR_ESTOPPED).  An exception inside ``f`` (including
KeyboardInterrupt from Ctrl-C, delivered while Python code runs in the
callback) also stops the run; ``reraise()`` raises it after the C call
returned, so the caller sees the original exception with its traceback.
The ctypes thunk is stored on the object: keep the Monitor referenced for
as long as C may call it (the binding holds it for the duration of the run).
"""


class Monitor:
    def __init__(self, cfunctype, convert, user_fn=None, every=1,
                 record=None):
        self.user_fn = user_fn
        self.convert = convert
        self.every = max(1, int(every))
        self.record = record      # list to append converted infos, or None
        self.error = None
        self.calls = 0
        self.c_fn = cfunctype(self._call)

    def _call(self, info_ptr, user):
        try:
            self.calls += 1
            info = None
            if self.record is not None or self.user_fn is not None:
                info = self.convert(info_ptr.contents)
            if self.record is not None and (self.calls - 1) % self.every == 0:
                self.record.append(info)
            if self.user_fn is not None:
                return 1 if self.user_fn(info) else 0
            return 0
        except BaseException as e:  # noqa: B902 - re-raised by reraise()
            self.error = e
            return 1

    def reraise(self):
        if self.error is not None:
            e, self.error = self.error, None
            raise e
