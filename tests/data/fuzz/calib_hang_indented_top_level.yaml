%YAML:1.
 or  : 2
 %YAML:1.0
-:--
image_width:40
image_height: 2.#
K1: !!ope%n