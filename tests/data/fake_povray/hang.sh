#!/bin/sh
# A POV-Ray stand-in that never finishes.
sleep 30
