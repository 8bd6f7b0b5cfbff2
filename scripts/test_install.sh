#!/bin/sh
echo "test_install: nothing yet"
