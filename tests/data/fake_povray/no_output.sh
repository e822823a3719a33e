#!/bin/sh
# A POV-Ray stand-in that exits cleanly without writing the image.
exit 0
