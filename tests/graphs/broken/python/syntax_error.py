import visatec

class Broken(visatec.Node)
    type = "py.Broken"
