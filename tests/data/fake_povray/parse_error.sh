#!/bin/sh
# A POV-Ray stand-in that fails to parse, as povray does: message on stderr, exit 1.
echo "File: scene.pov  Line: 3" >&2
echo "Parse Error: Expected object or directive, undeclared identifier found instead" >&2
exit 1
