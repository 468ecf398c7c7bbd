"""Node types written in Python for pipelines/python_filter.yaml.

A graph names this file under `python:`; each visatec.Node subclass defined
here becomes a node type, checked and listed like a C++ one
(`visatec nodes py.CannyEdges --python pipelines/python_nodes.py`).
"""
import cv2
import visatec


class CannyEdges(visatec.Node):
    """Canny edges with cv2 (8-bit grey in, 0/255 edges out)."""
    type = "py.CannyEdges"
    inputs = [visatec.Input("image", "image", "an 8-bit grey or BGR image")]
    outputs = [visatec.Output("image", "image", "255 on edges, 0 elsewhere")]
    params = [
        visatec.Param("low", 50.0, "the lower hysteresis threshold", minimum=0, maximum=1000),
        visatec.Param("high", 150.0, "the upper hysteresis threshold", minimum=0, maximum=1000),
        visatec.Param("aperture", 3, "the Sobel aperture", choices=[3, 5, 7]),
    ]
    concurrent = True  # no state: ticks may overlap (each still runs under the GIL)

    def open(self, context):
        self.low = context.params["low"]
        self.high = context.params["high"]
        self.aperture = context.params["aperture"]

    def process(self, context):
        image = context["image"]
        if image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        return cv2.Canny(image, self.low, self.high, apertureSize=self.aperture)
