#!/bin/sh
# A POV-Ray stand-in that crashes.
kill -SEGV $$
