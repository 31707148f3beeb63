# Writes the text of INPUT into OUTPUT as the C string fleetform_ros2_loopback_config.
file(READ ${INPUT} text)
string(REPLACE "\\" "\\\\" text "${text}")
string(REPLACE "\"" "\\\"" text "${text}")
string(REPLACE "\n" "\\n\"\n\"" text "${text}")
file(WRITE ${OUTPUT} "/* Generated from ${INPUT}; do not edit. */\n"
                     "const char fleetform_ros2_loopback_config[] =\n\"${text}\";\n")
