#!/bin/sh
echo "test_cli: nothing yet"
